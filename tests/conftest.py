"""Shared fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def root() -> Path:
    """The repository root (where airspaces/ and scenarios/ live)."""
    return ROOT


FLEET_SOURCES = ("agents.agent", "utm.fleet.manager.service", "utm.fleet.run.router")
"""Modules whose functions or classes in a test module make it a fleet test."""


def _is_fleet_module(module: object) -> bool:
    """Whether a test module works with real fleet parts: it imports zenoh, the agent, the
    manager or the routers, or checks for processes left behind (it starts some)."""
    names = vars(module)
    if "zenoh" in names or "wait_no_descendants" in names:
        return True
    for value in names.values():
        source = getattr(value, "__module__", None) or getattr(value, "__name__", "")
        if isinstance(source, str) and source.startswith(FLEET_SOURCES):
            return True
    return False


SLOW_TESTS = (
    "tests/test_aged_neighbours.py::test_loss_and_delay_keep_the_bound_and_complete",
    "tests/test_aged_neighbours.py::test_the_own_share_holds_against_anywhere_within_reach",
    "tests/test_airspace_properties.py::test_arbitrary_text_gives_airspace_error",
    "tests/test_calc_speed.py::test_cli_quick_mode_writes_json_and_figure",
    "tests/test_city_report.py::",
    "tests/test_import_streets.py::test_formats_read_the_same_streets",
    "tests/test_import_streets.py::test_import_validates",
    "tests/test_import_streets.py::test_narrow_streets_are_narrowed_and_still_valid",
    "tests/test_junction_detour.py::test_a_uav_held_for_room_detours_in_utm_sim",
    "tests/test_junction_detour.py::test_the_fleets_pilot_detours_as_utm_sim_does",
    "tests/test_junction_through.py::test_traffic_through_two_close_clusters_completes",
    "tests/test_junctions.py::test_every_gallery_junction_completes_without_violations",
    "tests/test_junctions.py::test_without_the_rule_the_head_on_t_gridlocks",
    "tests/test_late_states.py::test_two_hosts_heard_late_in_spells_pass_a_head_on_t",
    "tests/test_numba_cache.py::test_kernels_are_cached_outside_the_package",
    "tests/test_overtaking.py::test_fast_uavs_overtake_with_the_default_gain_and_platoon_with_the",
    "tests/test_plainfile.py::test_damaged_plain_files_read_as_the_yaml_path_reads_them",
    "tests/test_planning.py::test_fast_uav_overtakes_in_a_narrow_tube_without_violations",
    "tests/test_planning.py::test_fast_uav_passes_the_slow_one_rather_than_queueing",
    "tests/test_recorder.py::test_a_crash_loses_at_most_the_last_second_and_a_restart_marks_the",
    "tests/test_report.py::test_trajectories_round_trip_and_replay",
    "tests/test_report.py::test_utm_sim_writes_the_report",
    "tests/test_routing_inflight.py::test_a_busy_run_re_routes_and_accounts_for_every_mission",
    "tests/test_routing_inflight.py::test_a_run_that_never_re_routes_flies_exactly_as_without",
    "tests/test_routing_inflight.py::test_cli_sim_reroute",
    "tests/test_rules_once.py::test_the_leg_after_the_last_is_one_convention_in_sim_and",
    "tests/test_scenario_placement.py::test_ten_thousand_starts_in_a_large_region_are_drawn",
    "tests/test_sim_safety.py::test_random_scenarios_keep_separation_and_tube",
    "tests/test_two_way_streets.py::test_generated_two_way_city_missions_complete",
    "tests/test_two_way_streets.py::test_parted_lanes_flow_where_one_centreline_gridlocks",
    "tests/test_warm_up.py::test_the_host_warm_up_leaves_no_kernel_to_its_control_loop",
)
"""Tests (node id prefixes) that take a second or more of one core each (``pytest -m "not
fleet" --durations=120``, Dec 2026): whole scenario runs, figure and video writers, fuzzing.
They are marked ``slow`` here, beside the ones marked in their modules, so that
``pytest -m "not fleet and not slow"`` runs the unit tests alone in under a minute."""


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Mark every test of a fleet module ``fleet``, and the measured long ones ``slow``
    (``pytest -m "not fleet and not slow"``: the unit tests alone)."""
    seen: dict[object, bool] = {}
    for item in items:
        if item.nodeid.startswith(SLOW_TESTS):
            item.add_marker(pytest.mark.slow)
        module = getattr(item, "module", None)
        if module is None:
            continue
        if module not in seen:
            seen[module] = _is_fleet_module(module)
        if seen[module]:
            item.add_marker(pytest.mark.fleet)


def pytest_sessionstart(session: pytest.Session) -> None:
    """Compile the law's numba kernels once, before any test starts agent processes.

    The kernels are cached on disk (``cache=True``): in a fresh checkout the first process to
    call them compiles them (about 3 s of CPU). Doing it here keeps that out of tests that
    start several agents at once and time them.
    """
    from utm.control.kernel import warm_up

    warm_up()
