"""Timing harness (draft): per-step parts of advance_implicit on the 500 m / 20-link duel."""
import sys, time
from pathlib import Path
import numpy as np
ROOT = Path("/work/wt/wreuse")
sys.path.insert(0, str(ROOT / "benchmarks")); sys.path.insert(0, str(ROOT / "tests"))
import bench_all as ba
from _support import moordyn_cases as mc
from tocabs.analysis.simulate import Run
from tocabs.core.compiling import entry
from tocabs.core.implicit import GAMMA, w_matrix, w_solve, _records, node_drag
from tocabs.core.stepper import DRAG_BLOCK, accept, project
from tocabs.core.rhs import evaluate, record_inner
from tocabs.core.slack import after_step_inner

@entry
def t_eval(reps, t, y, f, m, dr, wk):
    for _ in range(reps):
        evaluate(t, y, f, m, dr, wk)

@entry
def t_records(reps, m, wk, mem, vf):
    for _ in range(reps):
        _records(m, wk, mem, vf)

@entry
def t_drag(reps, m, wk, damp, vf):
    for _ in range(reps):
        node_drag(m, wk, damp, vf)

@entry
def t_wmatrix(reps, m, y, mem, g, free, dten, lk, un, pmat, pvec, emat, evec, held):
    for _ in range(reps):
        w_matrix(m, y, mem.mass, mem.length, mem.ten, mem.damp, g, free, dten, lk, un, pmat, pvec, emat, evec, held)

@entry
def t_wsolve(reps, m, g, mem, dten, lk, un, pmat, pvec, emat, evec, held, r, x, fnode, xnode, cvec):
    for _ in range(reps):
        w_solve(m, g, mem.mass, mem.length, dten, lk, un, pmat, pvec, emat, evec, held, r, x, fnode, xnode, cvec)

@entry
def t_record(reps, y, m, wk, out):
    for _ in range(reps):
        record_inner(y, m, wk, out, 0)

@entry
def t_accept(reps, y, ynew, lay, stats):
    for _ in range(reps):
        ynew[:] = y
        accept(ynew, lay, stats)

def clock(fn, *args, reps=20000):
    fn(1, *args)
    best = 1e9
    for _ in range(5):
        c0 = time.process_time(); fn(reps, *args); best = min(best, (time.process_time() - c0) / reps)
    return best * 1e6

case = mc.bench_tow(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
state = ba.start_state(case)
system = mc.tocabs_system(case, ba.DURATION, ba.OUTPUT, current=True, motion=True).with_settings(method="ros34pw2", rtol=1e-3, atol=1e-3)
run = Run(system, initial=state)
run.advance_chunk(run.times[:31])
pr = run.pr; m, dr, wk, lay = pr.arrays, pr.drive, pr.work, pr.layout
mem = run.memory; y = run.y.copy(); ny = y.size; nl = lay.n_links
f = np.zeros(ny); vf = np.zeros(3)
free = mem.damp[DRAG_BLOCK * (nl + 1):]
dten = np.empty(nl); lk = np.empty((nl, 2)); un = np.empty((nl, 3)); pmat = np.empty((nl + 1, 3, 3)); pvec = np.empty((nl + 1, 3))
emat = np.empty((nl + 1, 3, 3)); evec = np.empty((nl + 1, 3)); held = np.empty(nl + 1); fnode = np.empty((nl + 1, 3)); xnode = np.empty((nl + 1, 3)); cvec = np.empty(nl)
g = 1 / (0.1 * GAMMA)
evaluate(run.t, y, f, m, dr, wk)
print("ny", ny, "t", run.t)
print("evaluate   %.2f us" % clock(t_eval, run.t, y, f, m, dr, wk))
print("_records   %.2f us" % clock(t_records, m, wk, mem, vf))
print("node_drag  %.2f us" % clock(t_drag, m, wk, mem.damp.copy(), vf))
print("w_matrix   %.2f us" % clock(t_wmatrix, m, y, mem, g, free, dten, lk, un, pmat, pvec, emat, evec, held))
x = np.zeros(ny)
print("w_solve    %.2f us" % clock(t_wsolve, m, g, mem, dten, lk, un, pmat, pvec, emat, evec, held, f, x, fnode, xnode, cvec))
from tocabs.core.rhs import make_outputs
out = make_outputs(2, nl, lay.n_rigid, pr.n_surfaces)
print("record     %.2f us" % clock(t_record, y, m, wk, out))
stats = np.zeros(20); ynew = y.copy()
print("accept     %.2f us" % clock(t_accept, y, ynew, lay, stats))
# whole steps: the remaining 30 s
c0 = time.process_time(); s0 = run.stats.copy()
run.advance_chunk(run.times[31:])
c1 = time.process_time()
from tocabs.core.stepper import STAT_STEPS, STAT_RHS
ns = run.stats[STAT_STEPS] - s0[STAT_STEPS]
print("whole step %.2f us (%d steps, %d rhs), chunk %.2f ms" % ((c1 - c0) / ns * 1e6, ns, run.stats[STAT_RHS] - s0[STAT_RHS], (c1 - c0) * 1e3))
