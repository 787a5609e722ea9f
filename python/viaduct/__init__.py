"""Viaduct from Python: Eurocode dynamic checks of railway bridges (docs/python.md).

The same engine and the same results as the ``viaduct`` command line, without files in between:

    import viaduct
    r = viaduct.simulate("examples/skidtrask_ice2_moving_forces.json")
    r.summary["sections"][1]["max_abs_acceleration_ms2"]   # summary.json, as a dict
    r.history["t_s"], r.history.keys()                       # history.csv, as numpy arrays

    status, summary = viaduct.run("examples/smoke.json", "out")  # viaduct run ... -o out --no-report
    tables = viaduct.load("out")                                 # results.sqlite as pandas DataFrames

Units are SI throughout (m, s, N, kg), as in the files. Bad input raises ``viaduct.InputError``, a
``ValueError`` whose ``pointer`` is the JSON pointer of the offending value.
"""
import json
import os
import sqlite3

from . import _core
from ._core import InputError, Passage, modes, profile, simulate, trains

__all__ = ["InputError", "StoreDamaged", "Passage", "simulate", "modes", "trains", "profile", "run", "load"]


class StoreDamaged(ValueError):
    """A results.sqlite whose rows fail their checks (a wrong checksum, a tidy row that is not its case's
    record): raised by load(), naming the table and the row, instead of returning values nobody can trust."""



def run(campaign, out, threads=None, resume=False, quiet=True, *, repair=False, force=False, progress=None):
    """Run a campaign as ``viaduct run CAMPAIGN.json -o OUT --no-report`` does; return (status, summary).

    campaign: a dict, or the path of a CAMPAIGN.json (docs/campaign.md; relative file names in it are read
    from its folder, in a dict from the working folder). out: the output folder (results.sqlite, cases.csv,
    metrics.csv, campaign.json, summary.json). threads: OpenMP threads (None: all); resume: continue a
    stopped run in `out`; repair (with resume): rebuild a damaged store; force: run beyond max_cases;
    quiet=False prints the command line's progress bar and verdicts. progress: called as
    progress(finished, to_run) after each case this run finishes (from a worker thread, with the GIL); an
    exception raised in it stops the run (finished cases kept) and is raised by run().

    status is the command line's exit status: 0 all checks pass, 1 a check fails or is unresolved (its
    governing case not converged), 2 refused (message on
    stderr), 3 the run failed. summary is OUT/summary.json as a dict when the run completed (status 0 or
    1), else None; for a line (docs/campaign.md, "A whole line") it is OUT/line_summary.json, each bridge's own in
    OUT/bridges/<name>/. A campaign that does not parse raises InputError; Ctrl-C stops the run as it stops the
    command (finished cases kept; continue with resume=True) and raises KeyboardInterrupt. The GIL is
    released while the cases run. The compliance report is not written: ``viaduct report OUT`` writes it.
    """
    out = os.fspath(out)
    status = _core.run(campaign, out, threads, resume, repair, force, quiet, progress)
    summary = None
    # A line (a campaign with "bridges"): OUT/line_summary.json, each bridge's in OUT/bridges/<name>/.
    if isinstance(campaign, dict):
        line = "bridges" in campaign
    else:
        with open(campaign, encoding="utf-8") as f:  # it parsed in _core.run
            line = "bridges" in json.load(f)
    name = "line_summary.json" if line else "summary.json"
    if status in (0, 1):
        with open(os.path.join(out, name), encoding="utf-8") as f:
            summary = json.load(f)
    return status, summary


def _location_columns(metrics):
    """The tidy metrics' ``location`` ("x=20", "vehicle=3", "wheel=0", "") as numeric columns: ``x_m``
    (float, NaN where the location is no deck section), ``vehicle`` and ``wheel`` (nullable integers)."""
    import pandas as pd

    loc = metrics["location"].fillna("").astype(str)
    for column, prefix, kind in (("x_m", "x=", "float64"), ("vehicle", "vehicle=", "Int64"), ("wheel", "wheel=", "Int64")):
        text = loc.where(loc.str.startswith(prefix)).str.slice(len(prefix))
        metrics[column] = pd.to_numeric(text, errors="coerce").astype(kind)
    return metrics


def load(run_dir):
    """A run's results.sqlite as pandas DataFrames: {"cases", "metrics", "verdicts"}.

    "cases": one row per case (idx, key, group, train, band, speed_kmh, realisation, seed, status, message,
    metrics as JSON text, wall_time_s, checksum); "metrics": tidy, one row per case and metric (case_id,
    metric, location, value, unit; value None where a case has no value; and the location as numbers: x_m,
    vehicle, wheel, NaN/NA where it is not one); "verdicts": one row per check
    (id, status, value, limit_value, unit, utilisation, clause, limit_source, governing_*, note). A run
    with uncertain parameters (docs/uncertainty.md) adds "uncertain_runs" (run, parameter, pointer,
    value), "uncertain_responses" (check_id, run, value) and "uncertainty" (check_id, estimate, value,
    lower, upper, n). A run with design load effects (summary.json "design_load_effects", issue 39) adds
    "design_load_effects": one row per deck and section (kind "section": the Eq. (6.15) design moment and
    shear, each's governing model) and per deck and support (kind "support": the design reactions, uplift,
    the permanent reaction and the bearing's net minimum), ordered by kind, deck and x_m. The store's schema is campaigns/store/store.cpp's; the file is opened read-only. Every
    table carries its rows' checksum column (a viaduct-results/2 store's tidy tables have none).

    The store is verified first, as ``viaduct run --resume`` and ``viaduct report`` verify it: a damaged
    one (structure, a row's checksum, a metrics row that is not its case's record) raises StoreDamaged
    naming the table and the row; ``viaduct run CAMPAIGN.json -o DIR --resume --repair`` rebuilds it.
    """
    import pandas as pd  # only load() needs pandas

    path = os.path.join(os.fspath(run_dir), "results.sqlite")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no results.sqlite (is {run_dir} the output folder of a run?)")
    damage = _core.store_damage(path)
    if damage:
        raise StoreDamaged(f"{path} is damaged ({damage}): its results cannot be trusted; run `viaduct run "
                           "CAMPAIGN.json -o DIR --resume --repair` to keep the sound cases and run the others again")
    con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        frames = {
            "cases": pd.read_sql_query("SELECT * FROM cases ORDER BY idx", con),
            "metrics": _location_columns(pd.read_sql_query("SELECT * FROM metrics ORDER BY case_id, metric, location", con)),
            "verdicts": pd.read_sql_query("SELECT * FROM verdicts ORDER BY id", con),
        }
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        for name, order in (("uncertain_runs", "rowid"), ("uncertain_responses", "rowid"), ("uncertainty", "rowid"),
                            ("design_load_effects", "kind, deck, x_m")):
            if name in tables:
                frames[name] = pd.read_sql_query(f"SELECT * FROM {name} ORDER BY {order}", con)
        return frames
    finally:
        con.close()
