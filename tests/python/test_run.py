"""viaduct.run and viaduct.load against `viaduct run` of the same campaign."""
import json
import os

import pytest

import viaduct
from conftest import SOURCE_DIR, TINY_CAMPAIGN_CASES, read_json, run_cli, write_json


def results(summary):
    # What the C++ tests compare of summary.json (tests/campaigns/helpers.hpp summary_results): all but
    # provenance, the one block that differs between runs of the same campaign.
    s = dict(summary)
    assert "provenance" in s
    del s["provenance"]
    return s


def summary_file_results(path):
    return results(read_json(path))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The tiny campaign run once by the command line and once from Python (by path)."""
    from conftest import TINY_CAMPAIGN

    d = tmp_path_factory.mktemp("run")
    campaign = write_json(d / "campaign.json", TINY_CAMPAIGN)
    cli_status, _, err = run_cli("run", campaign, "-o", d / "cli", "--threads", "2", "--no-report", "-q")
    assert cli_status in (0, 1), err
    status, summary = viaduct.run(str(campaign), d / "py", threads=2)
    return {"dir": d, "campaign": campaign, "cli_status": cli_status, "status": status, "summary": summary}


def test_run_gives_the_command_lines_status_and_summary(runs):
    d = runs["dir"]
    assert runs["status"] == runs["cli_status"]
    assert runs["status"] in (0, 1)
    assert results(runs["summary"]) == summary_file_results(d / "cli" / "summary.json")
    # Byte for byte: the summary's results and the exports.
    assert json.dumps(results(runs["summary"])) == json.dumps(summary_file_results(d / "cli" / "summary.json"))
    for f in ("cases.csv", "metrics.csv", "campaign.json"):
        assert (d / "py" / f).read_bytes() == (d / "cli" / f).read_bytes(), f


def test_run_of_a_dict_is_the_run_of_its_file(runs, tiny_campaign, tmp_path):
    status, summary = viaduct.run(tiny_campaign, tmp_path / "dict", threads=1)
    assert status == runs["status"]
    assert results(summary) == results(runs["summary"])


def test_resume_of_a_finished_run_runs_nothing_and_says_the_same(runs):
    status, summary = viaduct.run(runs["campaign"], runs["dir"] / "py", resume=True)
    assert status == runs["status"]
    assert results(summary) == results(runs["summary"])


def test_a_bad_campaign_raises_with_its_pointer(tiny_campaign, tmp_path):
    tiny_campaign["trains"][0]["speeds"]["step_kmh"] = -35
    with pytest.raises(viaduct.InputError) as e:
        viaduct.run(tiny_campaign, tmp_path / "bad")
    assert e.value.pointer == "/trains/0/speeds/step_kmh", str(e.value)
    assert not os.path.exists(tmp_path / "bad" / "results.sqlite")


def test_a_refused_run_returns_status_2(runs, tiny_campaign, tmp_path):
    # Another campaign into a folder that holds this one's store: refused, as the command line refuses it.
    tiny_campaign["name"] = "test: another campaign"
    status, summary = viaduct.run(tiny_campaign, runs["dir"] / "py", resume=True)
    assert status == 2 and summary is None


def test_load_reads_the_store(runs):
    tables = viaduct.load(runs["dir"] / "py")
    assert set(tables) - {"design_load_effects"} == {"cases", "metrics", "verdicts"}
    cases, metrics, verdicts = tables["cases"], tables["metrics"], tables["verdicts"]
    # Issue 39: the design values as summary.json holds them, one row per deck and section.
    dle = runs["summary"].get("design_load_effects")
    if isinstance(dle, dict) and dle.get("decks"):
        rows = tables["design_load_effects"]
        sections = rows[rows["kind"] == "section"]
        want = [(d["deck"], s["x_m"], s.get("design", {}).get("moment_Nm")) for d in dle["decks"] for s in d.get("sections", [])]
        assert len(sections) == len(want)
        for (deck, x, m), (_, row) in zip(sorted(want, key=lambda w: (w[0], w[1])), sections.iterrows()):
            assert row["deck"] == deck and row["x_m"] == x
            assert (m is None and row["design_moment_Nm"] != row["design_moment_Nm"]) or row["design_moment_Nm"] == m
    else:
        assert "design_load_effects" not in tables
    assert len(cases) == TINY_CAMPAIGN_CASES
    assert list(cases["idx"]) == list(range(len(cases))) or len(set(cases["idx"])) == TINY_CAMPAIGN_CASES
    assert set(metrics["case_id"]) == set(cases["idx"])
    assert {"metric", "location", "value", "unit"} <= set(metrics.columns)
    # Issue 38: the location as numbers too ("x=20" -> x_m 20.0; "vehicle=3" -> vehicle 3).
    assert {"x_m", "vehicle", "wheel"} <= set(metrics.columns)
    at_x = metrics["location"].str.startswith("x=")
    assert at_x.any()
    assert (metrics.loc[at_x, "x_m"] == metrics.loc[at_x, "location"].str.slice(2).astype(float)).all()
    assert metrics.loc[~at_x, "x_m"].isna().all()
    on_vehicle = metrics["location"].str.startswith("vehicle=")
    assert (metrics.loc[on_vehicle, "vehicle"] == metrics.loc[on_vehicle, "location"].str.slice(8).astype(int)).all()
    assert metrics.loc[~on_vehicle, "vehicle"].isna().all()
    # One row per case and metric: as many as metrics.csv has data rows.
    with open(runs["dir"] / "py" / "metrics.csv") as f:
        assert len(metrics) == sum(1 for _ in f) - 1
    assert len(verdicts) == len(runs["summary"]["verdicts"])
    assert set(verdicts["id"]) == {v["id"] for v in runs["summary"]["verdicts"]}


def test_load_of_a_folder_without_a_store(tmp_path):
    with pytest.raises(FileNotFoundError):
        viaduct.load(tmp_path)


def test_progress_is_called_after_each_case(tiny_campaign, runs, tmp_path):
    calls = []
    status, summary = viaduct.run(tiny_campaign, tmp_path / "progress", threads=2, progress=lambda n, total: calls.append((n, total)))
    assert calls == [(n, TINY_CAMPAIGN_CASES) for n in range(1, TINY_CAMPAIGN_CASES + 1)]
    assert status == runs["status"] and results(summary) == results(runs["summary"])


def test_an_error_in_progress_stops_the_run_and_resume_finishes_it(tiny_campaign, runs, tmp_path):
    def stop_after_two(n, total):
        if n == 2:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        viaduct.run(tiny_campaign, tmp_path / "stopped", threads=1, progress=stop_after_two)
    # Cases of one block (campaigns/cases/cases.hpp) finish together: the run stops after that block.
    assert 2 <= len(viaduct.load(tmp_path / "stopped")["cases"]) < TINY_CAMPAIGN_CASES
    status, summary = viaduct.run(tiny_campaign, tmp_path / "stopped", resume=True)
    assert status == runs["status"] and results(summary) == results(runs["summary"])


def test_ctrl_c_stops_the_run_cleanly_and_resume_finishes_it(tiny_campaign, runs, tmp_path):
    # SIGINT during the case loop: the runner's handler stops it as it stops `viaduct run` (no new case,
    # the finished ones kept), run() raises KeyboardInterrupt, and Python's own handler is back afterwards.
    import signal

    def interrupt_once(n, total):
        if n == 1:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        viaduct.run(tiny_campaign, tmp_path / "interrupted", threads=1, progress=interrupt_once)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    # ... and really back at the OS level, not only in Python's record: a SIGINT now raises here.
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(1000):  # the handler runs between bytecodes
            pass
    assert 1 <= len(viaduct.load(tmp_path / "interrupted")["cases"]) < TINY_CAMPAIGN_CASES
    status, summary = viaduct.run(tiny_campaign, tmp_path / "interrupted", resume=True)
    assert status == runs["status"] and results(summary) == results(runs["summary"])


def test_load_reads_the_uncertain_tables(tmp_path):
    # A modal study with an uncertain damping ratio (docs/uncertainty.md): the runs, their responses and
    # the estimates come back as frames equal to summary.json's uncertainty block.
    campaign = {
        "schema": "viaduct-campaign/1",
        "name": "test: python uncertain",
        "bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0},
        "outputs": {"sections_m": [10.0]},
        "trains": [{"name": "hslm", "solver": "modal", "modal": {"n_modes": 1}, "trains": ["HSLM-A1"],
                    "speeds": {"kmh": [280, 295, 310]}}],
        "checks": {"line_speed_kmh": 260},
        "convergence": False,
        "uncertain": {"parameters": [{"pointer": "/bridge/damping_ratio", "name": "zeta", "distribution": "lognormal",
                                      "mean": 0.01, "cov": 0.4}], "samples": 16},
    }
    status, summary = viaduct.run(campaign, tmp_path / "u", threads=2)
    assert status in (0, 1)
    tables = viaduct.load(tmp_path / "u")
    assert {"uncertain_runs", "uncertain_responses", "uncertainty"} <= set(tables)
    u = summary["uncertainty"]
    runs = tables["uncertain_runs"]
    assert list(runs["value"]) == [r["values"][0] for r in u["run_values"]]
    assert set(runs["pointer"]) == {"/bridge/damping_ratio"}
    deck = u["checks"][0]
    assert list(tables["uncertain_responses"]["value"]) == deck["responses"]
    est = tables["uncertainty"].set_index("estimate")
    assert est.loc["probability_of_exceedance", "value"] == deck["probability_of_exceedance"]
    assert est.loc["characteristic_p95", "lower"] == deck["characteristic_bootstrap"][0]


def test_load_refuses_a_tampered_store(runs, tmp_path):
    # Issue 38: a changed value in the tidy metrics table (the one pandas reads) was returned without a word.
    import shutil
    import sqlite3

    d = tmp_path / "tampered"
    shutil.copytree(runs["dir"] / "py", d)
    con = sqlite3.connect(d / "results.sqlite")
    with con:
        row = con.execute("SELECT case_id, metric, location FROM metrics ORDER BY case_id, metric, location LIMIT 1").fetchone()
        con.execute("UPDATE metrics SET value = value * 2 WHERE case_id = ? AND metric = ? AND location = ?", row)
    con.close()
    with pytest.raises(viaduct.StoreDamaged) as e:
        viaduct.load(d)
    assert "table metrics, row (case " in str(e.value) and "wrong checksum" in str(e.value), str(e.value)
    assert isinstance(e.value, ValueError)
    # The sound store loads, each tidy row with its checksum.
    assert "checksum" in viaduct.load(runs["dir"] / "py")["metrics"].columns


def test_a_line_runs_as_the_command_line_runs_it(tmp_path):
    # docs/campaign.md "A whole line": viaduct.run on a line gives its status and line_summary.json, the bytes
    # of `viaduct run LINE.json --no-report`; a bad row raises at its row and column.
    line = read_json(os.path.join(SOURCE_DIR, "tests/reports/browser_line.json"))
    path = write_json(tmp_path / "line.json", line)
    cli_status, _, err = run_cli("run", path, "-o", tmp_path / "cli", "--threads", "2", "--no-report", "-q")
    status, summary = viaduct.run(line, tmp_path / "py", threads=2)
    assert status == cli_status == 1, err  # no comfort check: the line is incomplete
    assert summary["schema"] == "viaduct-line-summary/1"
    assert [b["name"] for b in summary["bridges"]] == ["A", "B", "C"]
    with open(tmp_path / "cli" / "line.csv", encoding="utf-8") as a, open(tmp_path / "py" / "line.csv", encoding="utf-8") as b:
        assert a.read() == b.read()
    line["bridges"][1]["damping_ratio"] = "high"
    with pytest.raises(viaduct.InputError) as e:
        viaduct.run(line, tmp_path / "bad", threads=2)
    assert e.value.pointer == "/bridges/1/damping_ratio"
