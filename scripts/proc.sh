# proc.sh (sourced by run_all.sh and scripts/apps.sh): stopping a job's whole process tree.
# stop_tree PID: SIGTERM to PID and all its descendants (stopped first, so that e.g. xargs cannot
# start another run between the signals; by PID, never by name)
tree_pids() { local c; echo "$1"; for c in $(ps -o pid= --ppid "$1" 2>/dev/null); do tree_pids "$c"; done; }
stop_tree() {
    local pids; pids=$(tree_pids "$1")
    # shellcheck disable=SC2086
    kill -STOP $pids 2>/dev/null; kill -TERM $pids 2>/dev/null; kill -CONT $pids 2>/dev/null
    wait "$1" 2>/dev/null
    return 0
}
