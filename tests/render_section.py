"""render_section.py SECTION RESULTS: print the report section render.SECTION (e.g. bench_floor_section)
renders from the measured tables of the results directory RESULTS (its timings/), as the --full
report reads them; for the shell tests of those tables."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from dt2report import model, render  # noqa: E402

m = model.Model.__new__(model.Model)   # only what the measured-table sections read
m.res, m.no_timings = sys.argv[2], False
doc = render.Renderer(m)
getattr(render, sys.argv[1])(doc)
print("\n".join(doc.lines))
