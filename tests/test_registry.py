"""Controller types and allocators come from their registries: the scenario schema and
``harv run --help`` read them, and a type from outside the package registers through the
``harv.controllers`` entry point and flies from a scenario through ``harv run``."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from aircraft.errors import InputError
from controllers import registry
from controllers.allocation import ALLOCATORS
from controllers.ndi import NDIParams
from harness.runlog import read_log
from harness.scenario import describe_schema, load_scenario

REPO = Path(__file__).resolve().parent.parent

# A rate damper from outside the package: stabilators against q, aileron against p, rudder against r.
PLUGIN = '''
from dataclasses import dataclass
from aircraft.errors import InputError
from controllers.registry import ControllerType, register
from controllers.types import EffectorCommands


@dataclass(frozen=True)
class DamperParams:
    k_q: float = 0.5     # rad of stabilator per rad/s of pitch rate

    @classmethod
    def from_mapping(cls, mapping, source, effectors):
        unknown = [k for k in mapping if k != "k_q"]
        if unknown:
            raise InputError(f"{source}: [controller] unknown key {unknown[0]!r}")
        return cls(**mapping)

    @staticmethod
    def describe():
        return ["k_q                rad of stabilator per rad/s of pitch rate; default 0.5"]


class Damper:
    def __init__(self, params, context):
        self.k_q, self.effectors, self.initial = params.k_q, context.effectors, context.initial

    def reset(self, initial_state):
        pass

    def step(self, t_s, state, reference):
        commands = list(self.initial.commands)
        for name in ("stab_left", "stab_right"):
            commands[self.effectors.channel_index(name)] += self.k_q * state.q_rps
        return EffectorCommands(tuple(commands), self.initial.throttle, {"damper_q_dps": state.q_rps * 57.2957795})


def register_types():
    register(ControllerType("rate-damper", DamperParams, Damper, summary="a pitch-rate damper (test plugin)"))
'''


@pytest.fixture()
def plugin_path(tmp_path):
    """A folder on PYTHONPATH with the damper module and its distribution's entry point."""
    (tmp_path / "harv_damper.py").write_text(PLUGIN)
    dist = tmp_path / "harv_damper-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: harv-damper\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[harv.controllers]\nrate-damper = harv_damper:register_types\n")
    return tmp_path


def _harv(args, plugin_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(plugin_path), str(REPO)]))
    return subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True,
                          env=env, cwd=REPO)


def test_a_controller_registered_from_outside_flies_from_a_scenario_through_harv_run(tmp_path, plugin_path):
    scenario = tmp_path / "damped.toml"
    scenario.write_text(textwrap.dedent("""
        [initial]
        v_mps = 150.0
        h_m = 3000.0
        alpha_deg = 6.0
        q_dps = 10.0
        [simulation]
        duration_s = 3.0
        [controller]
        type = "rate-damper"
        k_q = 0.5
    """))
    help_text = _harv(["run", "--help"], plugin_path).stdout
    assert "rate-damper" in help_text and "rad of stabilator per rad/s" in help_text
    damped = _harv(["run", str(scenario), "--out", str(tmp_path / "damped")], plugin_path)
    assert damped.returncode == 0, damped.stderr
    meta = json.loads((tmp_path / "damped" / "meta.json").read_text())
    assert meta["scenario"]["controller"]["type"] == "rate-damper"
    columns, table = read_log(tmp_path / "damped")
    col = {c: table[:, i] for i, c in enumerate(columns)}
    assert "damper_q_dps" in columns
    # the damper moves the stabilators with q (trailing edge down for a nose-up rate)
    assert col["stab_left_deg"][30] > 1.0
    # and damps the initial pitch rate faster than the free aircraft does
    scenario_free = tmp_path / "free.toml"
    scenario_free.write_text(scenario.read_text().replace('type = "rate-damper"\nk_q = 0.5', 'type = "open-loop"'))
    assert _harv(["run", str(scenario_free), "--out", str(tmp_path / "free")], plugin_path).returncode == 0
    free_columns, free = read_log(tmp_path / "free")
    q_free = free[:, free_columns.index("q_dps")]
    n = len(q_free) // 3                                  # after the first second
    assert np.max(np.abs(col["q_dps"][n:])) < 0.5 * np.max(np.abs(q_free[n:]))


def test_an_unknown_controller_type_is_one_line_with_the_nearest_name(tmp_path):
    scenario = tmp_path / "s.toml"
    scenario.write_text('[initial]\nv_mps = 150.0\n[controller]\ntype = "nid"\n')
    with pytest.raises(InputError, match=r"\[controller\] type: expected one of 'open-loop', 'ndi'.* \(did you mean 'ndi'\?\)"):
        load_scenario(scenario)


def test_the_help_lists_every_key_of_every_controller_type_with_range_and_default():
    text = describe_schema()
    for name, ctype in registry.types().items():
        assert f"type = {name!r}" in text
        for line in ctype.params.describe():
            assert line in text
    for key in ("k_p", "k_alpha", "alpha_dot_max_dps", "allocator", "roll_vectoring", "aileron_limit",
                "model_aero", "throttle"):
        assert any(line.split()[0] == key for line in NDIParams.describe()), key
    assert "(0, 1000] 1/s; default 30" in text             # a gain's range and the preset's default
    for name in ALLOCATORS:
        assert repr(name) in text                          # the allocator choices come from the registry


def test_the_rate_box_follows_the_allocator_not_its_name():
    assert ALLOCATORS["wls"].rate_box and not ALLOCATORS["daisy-chain"].rate_box
