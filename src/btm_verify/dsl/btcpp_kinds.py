"""The BehaviorTree.CPP 4 and Nav2 node kinds of the .bt language: their
names, child counts and ports (what the checker accepts).

Semantics: docs/btcpp-semantics.md (one row per kind, with the source file
it follows); code: interp/btcpp.py (interpreter) and ir/lower/btcpp.py.
A kind is written `KIND(port: value, …) NAME { children }`, like its XML.
"""
from __future__ import annotations

from dataclasses import dataclass, field

INT, BOOL, IGNORED, VAR, CASE = "int", "bool", "ignored", "variable", "case"


@dataclass(frozen=True)
class Kind:
    """One BT.CPP/Nav2 registration ID: `children` (min, max or None = any),
    `ports` {name: (type, default)}; IGNORED ports (times, rates, frames)
    are accepted with any value and do not change the semantics; `origin`
    names the source file the semantics follow."""

    name: str
    children: tuple
    origin: str
    ports: dict = field(default_factory=dict)
    gate: bool = False  # ticks its child or not by a nondeterministic choice


def _k(name, children, origin, ports=None, gate=False):
    return name, Kind(name, children, origin, dict(ports or {}), gate)


_BT = "behaviortree_cpp/src/"
_BTH = "behaviortree_cpp/include/behaviortree_cpp/"
_NAV = "nav2_behavior_tree/plugins/"
ONE = (1, 1)
MANY = (1, None)

KINDS: dict = dict([
    _k("Sequence", MANY, _BT + "controls/sequence_node.cpp"),
    _k("SequenceWithMemory", MANY, _BT + "controls/sequence_with_memory_node.cpp"),
    _k("ReactiveSequence", MANY, _BT + "controls/reactive_sequence.cpp"),
    _k("Fallback", MANY, _BT + "controls/fallback_node.cpp"),
    _k("ReactiveFallback", MANY, _BT + "controls/reactive_fallback.cpp"),
    _k("Parallel", MANY, _BT + "controls/parallel_node.cpp",
       {"success_count": (INT, -1), "failure_count": (INT, 1)}),
    _k("ParallelAll", MANY, _BT + "controls/parallel_all_node.cpp", {"max_failures": (INT, 1)}),
    _k("IfThenElse", (2, 3), _BT + "controls/if_then_else_node.cpp"),
    _k("WhileDoElse", (2, 3), _BT + "controls/while_do_else_node.cpp"),
    *[_k(f"Switch{n}", (n + 1, n + 1), _BTH + "controls/switch_node.h",
         {"variable": (VAR, None), **{f"case_{i}": (CASE, None) for i in range(1, n + 1)}})
      for n in range(2, 7)],
    _k("Inverter", ONE, _BT + "decorators/inverter_node.cpp"),
    _k("ForceSuccess", ONE, _BTH + "decorators/force_success_node.h"),
    _k("ForceFailure", ONE, _BTH + "decorators/force_failure_node.h"),
    _k("KeepRunningUntilFailure", ONE, _BTH + "decorators/keep_running_until_failure_node.h"),
    _k("Repeat", ONE, _BT + "decorators/repeat_node.cpp", {"num_cycles": (INT, None)}),
    _k("RetryUntilSuccessful", ONE, _BT + "decorators/retry_node.cpp", {"num_attempts": (INT, None)}),
    _k("RunOnce", ONE, _BTH + "decorators/run_once_node.h", {"then_skip": (BOOL, True)}),
    _k("Delay", ONE, _BT + "decorators/delay_node.cpp", {"delay_msec": (IGNORED, None)}),
    _k("Timeout", ONE, _BT + "decorators/timeout_node.cpp", {"msec": (IGNORED, None)}),
    # Nav2
    _k("PipelineSequence", MANY, _NAV + "control/pipeline_sequence.cpp"),
    _k("RecoveryNode", (2, 2), _NAV + "control/recovery_node.cpp", {"number_of_retries": (INT, 1)}),
    _k("RoundRobin", MANY, _NAV + "control/round_robin_node.cpp", {"wrap_around": (BOOL, False)}),
    _k("PersistentSequence", MANY, _NAV + "control/persistent_sequence.cpp",
       {"current_child_idx": (IGNORED, None)}),
    _k("NonblockingSequence", MANY, _NAV + "control/nonblocking_sequence.cpp"),
    _k("RateController", ONE, _NAV + "decorator/rate_controller.cpp", {"hz": (IGNORED, None)}, gate=True),
    _k("DistanceController", ONE, _NAV + "decorator/distance_controller.cpp",
       {"distance": (IGNORED, None), "global_frame": (IGNORED, None), "robot_base_frame": (IGNORED, None)},
       gate=True),
    _k("SpeedController", ONE, _NAV + "decorator/speed_controller.cpp",
       {p: (IGNORED, None) for p in ("min_rate", "max_rate", "min_speed", "max_speed", "filter_duration",
                                     "goal", "goals")}, gate=True),
    _k("GoalUpdatedController", ONE, _NAV + "decorator/goal_updated_controller.cpp",
       {"goal": (IGNORED, None), "goals": (IGNORED, None)}, gate=True),
    _k("PathLongerOnApproach", ONE, _NAV + "decorator/path_longer_on_approach.cpp",
       {"path": (IGNORED, None), "prox_len": (IGNORED, None), "length_factor": (IGNORED, None)}, gate=True),
    _k("SingleTrigger", ONE, _NAV + "decorator/single_trigger_node.cpp", gate=True),
])

DECORATOR_KINDS = frozenset(k for k, v in KINDS.items() if v.children == ONE)
# the kinds with a nondeterministic "now / not yet" per tick (time, goals, paths)
CHOICE_KINDS = frozenset(k for k, v in KINDS.items() if v.gate) | {"Delay", "Timeout"}


def switch_cases(kind: str) -> int:
    """N of SwitchN (0 for other kinds)."""
    return int(kind[6:]) if kind.startswith("Switch") else 0


def threshold(v: int, n: int) -> int:
    """BT.CPP's reading of a negative count: n + v + 1 (at least 0)."""
    return max(n + v + 1, 0) if v < 0 else v
