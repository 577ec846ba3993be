"""Scenario.srp_table() (issue 29): the DataFrame is `umbra srp-table`'s srp_table.csv, bad input is
umbra.InputError with the library's key path, and the progress callable can stop it."""

from __future__ import annotations

import pandas as pd
import pytest

import umbra

from conftest import EXAMPLES, run_cli


def test_srp_table_is_the_clis_csv(umbra_exe, tmp_path):
    s = umbra.Scenario.from_file(EXAMPLES / "dish_srp.json")
    df = s.srp_table(30, method="projection")
    assert len(df) == 13 * 7
    assert list(df.columns[:2]) == ["azimuth_deg", "elevation_deg"]
    run_cli(umbra_exe, "srp-table", EXAMPLES / "dish_srp.json", "--step-deg", "30", "--method", "projection",
            "--out", tmp_path, "--quiet")
    cli = pd.read_csv(tmp_path / "srp_table.csv", float_precision="round_trip")
    pd.testing.assert_frame_equal(df, cli, check_exact=True)
    # The Sun down +x pushes the spacecraft along -x.
    x = df[(df.azimuth_deg == 0) & (df.elevation_deg == 0)].iloc[0]
    assert x.force_x_N_per_W_m2 < 0


def test_srp_table_refuses_what_it_cannot_tabulate():
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.default().srp_table(10)
    assert info.value.key_path == "srp"
    s = umbra.Scenario.from_file(EXAMPLES / "dish_srp.json")
    with pytest.raises(umbra.InputError) as info:
        s.srp_table(7)
    assert info.value.key_path == "step_deg"
    with pytest.raises(TypeError):
        s.srp_table(30, progress="yes")


def test_srp_table_progress_and_its_exception_stops_it():
    s = umbra.Scenario.from_file(EXAMPLES / "dish_srp.json")
    seen = []
    s.srp_table(10, method="projection", progress=seen.append)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)

    def stop(fraction):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        s.srp_table(5, method="projection", progress=stop)
