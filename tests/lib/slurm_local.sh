# slurm_local.sh (sourced): a private one-node Slurm (munged, slurmctld, slurmd) for tests.
#   slurm_start DIR    generate DIR/slurm.conf (private ports; state, spool, log and pid files
#                      and the munge socket under DIR), start the daemons, wait until the node
#                      is idle; exports SLURM_CONF. Returns non-zero (with a reason) on failure.
#   slurm_stop         stop the daemons this started, by PID (never by name)
# Needs root (SlurmUser=root), the Debian packages slurm-wlm and munge (scripts/deps.sh test),
# and /etc/munge/munge.key (created by the munge package).
SLURM_PIDS=""
slurm_start() {
    SD=$1
    mkdir -p "$SD/state" "$SD/spool" "$SD/munge" "$SD/log" || return 1
    [ -r /etc/munge/munge.key ] || { echo "slurm_start: /etc/munge/munge.key missing (install munge)"; return 1; }
    id munge > /dev/null 2>&1 || { echo "slurm_start: no user munge (install munge)"; return 1; }
    chown munge:munge "$SD/munge" && chmod 755 "$SD/munge" && chmod 755 "$SD" || return 1
    # munged as user munge, on a private socket: a system munged (if any) is not touched
    runuser -u munge -- /usr/sbin/munged --socket="$SD/munge/munge.socket" \
        --pid-file="$SD/munge/munged.pid" --log-file="$SD/munge/munged.log" \
        --seed-file="$SD/munge/munged.seed" --key-file=/etc/munge/munge.key ||
        { echo "slurm_start: munged failed: $(tail -n 1 "$SD/munge/munged.log" 2>/dev/null)"; return 1; }
    slurm_wait_file "$SD/munge/munged.pid" || { echo "slurm_start: munged wrote no pid file"; return 1; }
    SLURM_PIDS="$(cat "$SD/munge/munged.pid")"
    host=$(hostname -s)
    # private ports: two free ones above 20000, picked from the PID
    p=$((20000 + ($$ % 20000) * 2))
    while ss -ltn 2>/dev/null | awk '{print $4}' | grep -q -E ":($p|$((p + 1)))\$"; do p=$((p + 2)); done
    mem=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
    cat > "$SD/slurm.conf" <<CONF
ClusterName=dt2test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$p
SlurmdPort=$((p + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SD/munge/munge.socket
StateSaveLocation=$SD/state
SlurmdSpoolDir=$SD/spool
SlurmctldPidFile=$SD/slurmctld.pid
SlurmdPidFile=$SD/slurmd.pid
SlurmctldLogFile=$SD/log/slurmctld.log
SlurmdLogFile=$SD/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=300
KillWait=5
InactiveLimit=0
Waittime=0
NodeName=$host CPUs=2 RealMemory=$mem State=UNKNOWN
PartitionName=dt2test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$SD/slurm.conf"
    /usr/sbin/slurmctld -f "$SLURM_CONF" || { echo "slurm_start: slurmctld failed: $(tail -n 2 "$SD/log/slurmctld.log")"; return 1; }
    slurm_wait_file "$SD/slurmctld.pid" || { echo "slurm_start: slurmctld wrote no pid file: $(tail -n 2 "$SD/log/slurmctld.log")"; return 1; }
    SLURM_PIDS="$SLURM_PIDS $(cat "$SD/slurmctld.pid")"
    /usr/sbin/slurmd -f "$SLURM_CONF" || { echo "slurm_start: slurmd failed: $(tail -n 2 "$SD/log/slurmd.log")"; return 1; }
    slurm_wait_file "$SD/slurmd.pid" || { echo "slurm_start: slurmd wrote no pid file: $(tail -n 2 "$SD/log/slurmd.log")"; return 1; }
    SLURM_PIDS="$SLURM_PIDS $(cat "$SD/slurmd.pid")"
    i=0
    until sinfo -h -n "$host" -o %t 2>/dev/null | grep -q -E '^(idle|mix|alloc)'; do
        i=$((i + 1))
        [ $i -gt 300 ] && { echo "slurm_start: node $host not idle after 30 s: $(sinfo -h -o '%t %E' 2>&1 | head -1)"; return 1; }
        sleep 0.1
    done
    return 0
}
slurm_wait_file() { i=0; while [ ! -s "$1" ]; do i=$((i + 1)); [ $i -gt 100 ] && return 1; sleep 0.1; done; }
slurm_stop() {
    for p in $SLURM_PIDS; do kill -TERM "$p" 2>/dev/null; done
    for p in $SLURM_PIDS; do
        i=0; while kill -0 "$p" 2>/dev/null && [ $i -lt 100 ]; do i=$((i + 1)); sleep 0.1; done
        kill -KILL "$p" 2>/dev/null
    done
    SLURM_PIDS=""
}
