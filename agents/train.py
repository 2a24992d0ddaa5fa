"""Train a Stable-Baselines3 reference agent on the gust-alleviation env.

Usage::

    python agents/train.py --algo sac --config configs/sac.yaml \
        --env-config configs/env/cs25.yaml --timesteps 50000 --seed 0 --out runs/sac-cs25 \
        [--resume | --overwrite] [--n-envs K] [--eval-freq F] [--eval-episodes N] \
        [--checkpoint-freq F] [--device cpu] [--no-progress] [--verbose 0|1|2]

The hyperparameter file follows rl-baselines3-zoo: its top-level key is the env id
``gustenv/GustAlleviation-v0``; under it ``n_envs``, ``n_timesteps``, ``policy``, ``normalize``
(bool, dict or the zoo's string ``"{'norm_obs': True, 'norm_reward': False}"``),
``policy_kwargs`` (the zoo's string ``"dict(net_arch=[64, 64])"`` or a mapping), ``env_kwargs``
(GustEnvConfig overrides), for TD3/DDPG ``noise_type`` / ``noise_std``, the zoo's ``frame_stack``
(an integer >= 1: SB3's ``VecFrameStack`` outside ``VecNormalize``, recorded among the
``hyperparameters`` of ``config.yaml``), and the keyword arguments of the algorithm class
(``learning_rate`` may be ``lin_3e-4`` for a linear decay). ``--algo recurrentppo`` is
sb3-contrib's RecurrentPPO (``policy: MlpLstmPolicy``; the zoo's ``ppo_lstm``). The env file
(``--env-config``) holds GustEnvConfig fields with a nested ``gusts:`` mapping of
GustDistribution fields; it overrides ``env_kwargs``. Unknown keys and invalid values (types and
ranges of the numeric hyperparameters: :data:`HYPER_RULES`) are errors that name the file and the
key (exit code 2), found before anything is built or written.

Training uses :class:`gustenv.envs.sb3.GustAlleviationSB3VecEnv` (scenario set "train") in
``VecMonitor`` and ``VecNormalize``; an ``EvalCallback`` scores the deterministic policy on a
separate env of the fixed "validation" scenarios (its ``VecNormalize`` statistics are
synchronised from the training env at each evaluation). ``mach`` may be a list in the env file
(``mach: [0.3, 0.5, 0.7]``): the sub-environments are then split into one block per Mach number,
and the evaluation env has one sub-environment per Mach number (``--eval-episodes`` each).
Frequencies (``--eval-freq``, ``--checkpoint-freq``) are in env steps summed over the
sub-environments. SB3 trains in whole rollouts (PPO, A2C: ``n_steps`` per env) or whole vector
steps (SAC, TD3, DDPG), so a run ends at the first such boundary at or after ``--timesteps``
(said when it is later); the progress bar counts the run's steps from its start to that end.

Outputs in ``--out``: ``model.zip``, ``vecnormalize.pkl`` (if normalising), ``config.yaml`` (the
resolved settings; written when training starts with ``status: running``, at the end with
``finished`` or ``interrupted`` and the step count), ``train_log.csv`` (timesteps, wall time,
steps/s, eval mean reward; one row per evaluation and a last one at the final step, which gets
a final evaluation), ``checkpoints/`` (model, VecNormalize, replay buffer for off-policy
algorithms, and a completion marker ``rl_model_<N>_steps.json`` written last; a last checkpoint
at the end), ``eval/evaluations.npz`` and ``best_model.zip`` (EvalCallback), ``tb/``
(TensorBoard, if installed). Every file is written to a temporary and renamed into place, so a
kill leaves no partial file; a checkpoint without its marker, or whose files do not match the
sizes and SHA-256 digests in it, is incomplete.

An existing run in ``--out`` is never overwritten or mixed with another: training into a folder
that holds one exits with code 2 unless ``--resume`` or ``--overwrite`` (which removes that
run's files, :data:`RUN_FILES` and :data:`RUN_DIRS`, and nothing else) is given.

``--resume`` continues the run in ``--out`` (refused if its :data:`RESUME_KEYS` settings in
``config.yaml`` differ, e.g. another seed) from its newest complete checkpoint (model,
VecNormalize statistics, replay buffer) with ``reset_num_timesteps=False``, and trains only the
steps left up to ``--timesteps``. An incomplete or damaged newer checkpoint (truncated zip,
VecNormalize missing or truncated, no marker) is reported and removed, and the previous complete
one is used. The log rows and evaluations up to the checkpoint are kept (``eval/evaluations.npz``
is continued, not restarted); those after it, from the discarded steps, are dropped.

SIGINT (Ctrl-C) or SIGTERM stops training cleanly: at the start of the next rollout (after the
current rollout and its update; for the off-policy algorithms after the current vector step), so
that every counted step has been trained on or stored; then ``model.zip``, ``config.yaml``
(``status: interrupted``) and a checkpoint at that step count are written, and the exit code is
:data:`EXIT_INTERRUPTED` (130). ``--resume`` then continues to ``--timesteps`` exactly as an
uninterrupted run would end. A second signal stops at once (exit code 130, nothing saved since
the last checkpoint).

The same ``--seed`` gives the same model on the CPU: ``set_random_seed`` seeds Python, numpy and
torch, and the training and evaluation envs are seeded from it.
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import csv
import dataclasses
import hashlib
import json
import math
import os
import re
import shutil
import signal
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import yaml

ENV_ID = "gustenv/GustAlleviation-v0"
#: the env ids a hyperparameter file may be keyed by (the clamped airfoil and the two elastic
#: tasks, gustenv.envs.presets); the file's one top-level key says which env is trained
ENV_IDS = (
    ENV_ID,
    "gustenv/AeroelasticGustAlleviation-v0",
    "gustenv/FlutterSuppression-v0",
)
#: key of the env file that is not a GustEnvConfig field: per-episode domain randomisation
#: (gustenv.envs.DomainRandomization fields)
RANDOMIZATION_KEY = "randomization"
#: "recurrentppo" is sb3-contrib's RecurrentPPO (LSTM policy; the zoo calls it ppo_lstm)
ALGORITHMS = ("ppo", "sac", "td3", "a2c", "ddpg", "recurrentppo")
OFF_POLICY = ("sac", "td3", "ddpg")
#: keys of the hyperparameter file that are not keyword arguments of the algorithm
SPECIAL_KEYS = (
    "n_envs",
    "n_timesteps",
    "policy",
    "normalize",
    "policy_kwargs",
    "env_kwargs",
    "noise_type",
    "noise_std",
    "frame_stack",
)
#: keyword arguments of the algorithm that the script sets itself
RESERVED_KEYS = ("env", "seed", "device", "tensorboard_log", "verbose", "_init_setup_model")
NOISE_TYPES = ("normal", "ornstein-uhlenbeck")
CHECKPOINT_PREFIX = "rl_model"
LOG_COLUMNS = ("timesteps", "wall_time_s", "steps_per_s", "eval_mean_reward", "eval_std_reward")
#: files and folders of a run in --out (what --overwrite removes, and nothing else)
RUN_FILES = ("model.zip", "vecnormalize.pkl", "config.yaml", "train_log.csv", "best_model.zip")
RUN_DIRS = ("checkpoints", "eval", "tb")
#: settings of config.yaml that a resumed run must share with the run in --out
RESUME_KEYS = (
    "algo",
    "seed",
    "n_envs",
    "policy",
    "normalize",
    "policy_kwargs",
    "hyperparameters",
    "env_config",
)
#: exit code after an interrupt (SIGINT / SIGTERM): 128 + SIGINT, as a shell reports Ctrl-C
EXIT_INTERRUPTED = 130


class ConfigError(ValueError):
    """A malformed or invalid configuration file (reported with the file and key)."""


# ---------------------------------------------------------------------- configuration
def _load_yaml(path: Path) -> Any:
    if not path.is_file():
        raise ConfigError(f"{path}: file not found")
    try:
        with path.open(encoding="utf-8") as handle:
            return yaml.safe_load(handle)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {exc}") from None


def _algo_class(algo: str):
    if algo == "recurrentppo":
        try:
            from sb3_contrib import RecurrentPPO
        except ImportError:
            raise ConfigError(
                "--algo recurrentppo needs sb3-contrib: pip install sb3-contrib"
            ) from None
        return RecurrentPPO
    import stable_baselines3

    return getattr(stable_baselines3, algo.upper())


def _constructor_keys(cls) -> set[str]:
    import inspect

    return set(inspect.signature(cls.__init__).parameters) - {"self", "policy"}


def parse_normalize(value: Any, where: str) -> dict[str, Any] | None:
    """The VecNormalize keyword arguments of the ``normalize`` entry (None: no normalisation)."""
    if isinstance(value, str):
        try:
            value = ast.literal_eval(value)
        except (ValueError, SyntaxError):
            raise ConfigError(
                f"{where}: normalize must be true/false or a dict such as "
                f"\"{{'norm_obs': True, 'norm_reward': False}}\", got {value!r}"
            ) from None
    if isinstance(value, bool):
        return {} if value else None
    if isinstance(value, dict):
        allowed = {"norm_obs", "norm_reward", "clip_obs", "clip_reward", "gamma", "epsilon"}
        unknown = sorted(set(value) - allowed)
        if unknown:
            raise ConfigError(
                f"{where}: unknown key(s) {unknown} in normalize; allowed: {sorted(allowed)}"
            )
        return dict(value)
    raise ConfigError(f"{where}: normalize must be a bool or a dict, got {value!r}")


def parse_policy_kwargs(value: Any, where: str) -> dict[str, Any]:
    """The policy keyword arguments: a mapping, or the zoo's string ``"dict(...)"``."""
    if value is None:
        return {}
    if isinstance(value, str):
        import torch.nn as nn

        namespace = {"__builtins__": {}, "dict": dict, "nn": nn, "list": list, "tuple": tuple}
        try:
            value = eval(value, namespace)  # noqa: S307 - the zoo's format, names restricted
        except Exception as exc:
            raise ConfigError(
                f"{where}: policy_kwargs {value!r} does not evaluate: {exc}"
            ) from None
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: policy_kwargs must be a dict, got {value!r}")
    return value


def _schedule(value: Any, key: str, where: str):
    """``lin_3e-4`` -> a linear schedule from 3e-4 to 0 (as in the zoo); numbers pass."""
    if isinstance(value, str):
        start = _linear_start(value, key, where)
        return lambda progress_remaining: progress_remaining * start
    return value


def _linear_start(text: str, key: str, where: str) -> float:
    """The start value of the zoo's ``lin_<number>`` schedule (a number > 0)."""
    match = re.fullmatch(r"lin_(.+)", text)
    start = _as_float(match.group(1)) if match else None
    if start is None or not start > 0 or not math.isfinite(start):
        raise ConfigError(
            f"{where}: {key} must be a number > 0 or 'lin_<number > 0>', got {text!r}"
        )
    return start


def _as_float(value: Any) -> float | None:
    """A real number from a YAML value (numbers, and strings such as '1e-3' that YAML 1.1
    leaves as text); None for anything else (bools included)."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return None
    return None


#: checks of the numeric hyperparameters of the SB3 algorithms: key -> (kind, low, high, text);
#: kind "int" (whole numbers), "float", "schedule" (a float or 'lin_<float>'), "bool"; bounds
#: inclusive, None for none
HYPER_RULES: dict[str, tuple[str, float | None, float | None, str]] = {
    "n_steps": ("int", 1, None, "an integer >= 1"),
    "batch_size": ("int", 1, None, "an integer >= 1"),
    "n_epochs": ("int", 1, None, "an integer >= 1"),
    "buffer_size": ("int", 1, None, "an integer >= 1"),
    "learning_starts": ("int", 0, None, "an integer >= 0"),
    "gradient_steps": ("int", -1, None, "an integer >= -1 (-1: one per env step)"),
    "target_update_interval": ("int", 1, None, "an integer >= 1"),
    "policy_delay": ("int", 1, None, "an integer >= 1"),
    "sde_sample_freq": ("int", -1, None, "an integer >= -1"),
    "stats_window_size": ("int", 1, None, "an integer >= 1"),
    "gamma": ("float", 0.0, 1.0, "a number in [0, 1]"),
    "gae_lambda": ("float", 0.0, 1.0, "a number in [0, 1]"),
    "tau": ("float", 0.0, 1.0, "a number in [0, 1]"),
    "max_grad_norm": ("float", 0.0, None, "a number > 0"),
    "vf_coef": ("float", 0.0, None, "a number >= 0"),
    "rms_prop_eps": ("float", 0.0, None, "a number > 0"),
    "target_policy_noise": ("float", 0.0, None, "a number >= 0"),
    "target_noise_clip": ("float", 0.0, None, "a number >= 0"),
    "noise_std": ("float", 0.0, None, "a number >= 0"),
    "learning_rate": ("schedule", 0.0, None, "a number > 0 or 'lin_<number > 0>'"),
    "clip_range": ("schedule", 0.0, None, "a number > 0 or 'lin_<number > 0>'"),
    "use_sde": ("bool", None, None, "true or false"),
    "normalize_advantage": ("bool", None, None, "true or false"),
    "optimize_memory_usage": ("bool", None, None, "true or false"),
    "use_sde_at_warmup": ("bool", None, None, "true or false"),
    "use_rms_prop": ("bool", None, None, "true or false"),
}
#: rules whose lower bound is exclusive (a value of exactly ``low`` is refused)
_EXCLUSIVE_LOW = ("max_grad_norm", "rms_prop_eps", "learning_rate", "clip_range")


def check_hyperparameters(hyper: dict[str, Any], where: str) -> dict[str, Any]:
    """Check the numeric hyperparameters (:data:`HYPER_RULES` and a few special keys).

    Parameters
    ----------
    hyper : dict
        Entries of the hyperparameter file.
    where : str
        ``"file: env id"`` for the messages.

    Returns
    -------
    dict
        ``hyper`` with numbers given as text (``"1e-3"``, which YAML 1.1 reads as a string)
        converted to numbers and whole floats of integer keys to ``int``; ``lin_`` schedules stay
        strings.

    Raises
    ------
    ConfigError
        Naming the key, the allowed values and the value given.
    """
    out = dict(hyper)
    for key, value in hyper.items():
        if key in HYPER_RULES:
            kind, low, high, text = HYPER_RULES[key]
            if kind == "bool":
                if not isinstance(value, bool):
                    raise ConfigError(f"{where}: {key} must be {text}, got {value!r}")
                continue
            if kind == "schedule" and isinstance(value, str) and value.startswith("lin_"):
                _linear_start(value, key, where)
                continue
            number = _as_float(value)
            ok = number is not None and math.isfinite(number)
            if ok and kind == "int":
                ok = number == int(number)
            if ok and low is not None:
                ok = number > low if key in _EXCLUSIVE_LOW else number >= low
            if ok and high is not None:
                ok = number <= high
            if not ok:
                raise ConfigError(f"{where}: {key} must be {text}, got {value!r}")
            out[key] = int(number) if kind == "int" else number
        elif key == "clip_range_vf" and value is not None:
            if isinstance(value, str) and value.startswith("lin_"):
                _linear_start(value, key, where)
            else:
                number = _as_float(value)
                if number is None or not number > 0 or not math.isfinite(number):
                    raise ConfigError(
                        f"{where}: clip_range_vf must be null, a number > 0 or 'lin_<number>', "
                        f"got {value!r}"
                    )
                out[key] = number
        elif key == "target_kl" and value is not None:
            number = _as_float(value)
            if number is None or not number > 0 or not math.isfinite(number):
                raise ConfigError(f"{where}: target_kl must be null or a number > 0, got {value!r}")
            out[key] = number
        elif key == "ent_coef":
            if isinstance(value, str) and re.fullmatch(r"auto(_.+)?", value):
                if value != "auto" and not (_as_float(value[5:]) or 0) > 0:
                    raise ConfigError(
                        f"{where}: ent_coef must be a number >= 0, 'auto' or 'auto_<number > 0>', "
                        f"got {value!r}"
                    )
                continue
            number = _as_float(value)
            if number is None or not number >= 0 or not math.isfinite(number):
                raise ConfigError(
                    f"{where}: ent_coef must be a number >= 0 (or 'auto' for SAC), got {value!r}"
                )
            out[key] = number
        elif key == "train_freq":
            ok = isinstance(value, int) and not isinstance(value, bool) and value >= 1
            if isinstance(value, list) and len(value) == 2:
                n, unit = value
                ok = (isinstance(n, int) and not isinstance(n, bool) and n >= 1) and unit in (
                    "step",
                    "episode",
                )
                if ok:
                    out[key] = (n, unit)
            if not ok:
                raise ConfigError(
                    f"{where}: train_freq must be an integer >= 1 or [n >= 1, 'step'|'episode'], "
                    f"got {value!r}"
                )
    return out


def load_hyperparameters(path: Path, algo: str) -> dict[str, Any]:
    """Read and check an rl-baselines3-zoo style hyperparameter file.

    Parameters
    ----------
    path : Path
        The YAML file.
    algo : str
        Algorithm name, a key of :data:`ALGORITHMS`.

    Returns
    -------
    dict
        The entries under :data:`ENV_ID`, checked (:func:`check_hyperparameters`; schedules and
        the zoo's strings stay strings).

    Raises
    ------
    ConfigError
        For a missing env id, an unknown key or a value of the wrong type.
    """
    data = _load_yaml(path)
    env_id = hyperparameter_env_id(path, data)
    hyper = data[env_id]
    if not isinstance(hyper, dict):
        raise ConfigError(f"{path}: {env_id!r} must map to a dict of settings, got {hyper!r}")
    allowed = (_constructor_keys(_algo_class(algo)) - set(RESERVED_KEYS)) | set(SPECIAL_KEYS)
    for key in hyper:
        if key not in allowed:
            raise ConfigError(
                f"{path}: unknown key {key!r} under {env_id!r} for {algo.upper()}; "
                f"allowed: {sorted(allowed)}"
            )
    where = f"{path}: {env_id}"
    for key in ("n_envs", "n_timesteps", "frame_stack"):
        if key in hyper:
            value = hyper[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 1:
                raise ConfigError(f"{where}: {key} must be a number >= 1, got {value!r}")
            if float(value) != int(value):
                raise ConfigError(f"{where}: {key} must be a whole number, got {value!r}")
    if "env_kwargs" in hyper and not isinstance(hyper["env_kwargs"] or {}, dict):
        raise ConfigError(f"{where}: env_kwargs must be a dict, got {hyper['env_kwargs']!r}")
    if "noise_type" in hyper:
        if algo not in ("td3", "ddpg"):
            raise ConfigError(f"{where}: noise_type applies to td3/ddpg, not {algo}")
        if hyper["noise_type"] not in NOISE_TYPES:
            raise ConfigError(
                f"{where}: noise_type must be one of {NOISE_TYPES}, got {hyper['noise_type']!r}"
            )
    parse_normalize(hyper.get("normalize", False), where)
    parse_policy_kwargs(hyper.get("policy_kwargs"), where)
    return check_hyperparameters(hyper, where)


def hyperparameter_env_id(path: Path, data: Any = None) -> str:
    """The env id that keys a hyperparameter file (its one top-level key, from :data:`ENV_IDS`).

    Raises
    ------
    ConfigError
        If the file has not exactly one top-level key or it is not a known env id.
    """
    if data is None:
        data = _load_yaml(path)
    keys = list(data) if isinstance(data, dict) else type(data).__name__
    if not isinstance(data, dict) or len(data) != 1 or next(iter(data)) not in ENV_IDS:
        raise ConfigError(
            f"{path}: expected the top-level key to be one env id from {list(ENV_IDS)}, got {keys}"
        )
    return next(iter(data))


def _tuples(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value


def load_env_overrides(path: Path | None) -> dict[str, Any]:
    """Read an env configuration file: GustEnvConfig fields, ``gusts:`` GustDistribution fields."""
    if path is None:
        return {}
    data = _load_yaml(path)
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of GustEnvConfig fields, got {data!r}")
    check_env_keys(data, str(path))
    return data


def check_env_keys(data: dict[str, Any], where: str) -> None:
    """Refuse keys that are not GustEnvConfig (or, under ``gusts``, GustDistribution) fields."""
    from gustenv.envs.config import GustDistribution, GustEnvConfig

    env_fields = GustEnvConfig.field_names()
    for key in data:
        if key == RANDOMIZATION_KEY:
            from gustenv.envs.randomization import DomainRandomization

            try:
                DomainRandomization.from_dict(data[key] or {})
            except ValueError as exc:
                raise ConfigError(f"{where}: {RANDOMIZATION_KEY}: {exc}") from None
            continue
        if key not in env_fields:
            raise ConfigError(
                f"{where}: unknown key {key!r}; GustEnvConfig fields are {list(env_fields)}"
            )
    gusts = data.get("gusts")
    if gusts is not None:
        if not isinstance(gusts, dict):
            raise ConfigError(f"{where}: gusts must be a mapping of GustDistribution fields")
        gust_fields = [f.name for f in dataclasses.fields(GustDistribution)]
        for key in gusts:
            if key not in gust_fields:
                raise ConfigError(
                    f"{where}: unknown key 'gusts.{key}'; GustDistribution fields are {gust_fields}"
                )


def build_env_config(layers: list[tuple[str, dict[str, Any]]], env_id: str = ENV_ID):
    """A GustEnvConfig from override layers (later layers win; ``gusts`` merged per field).

    The base is the env id's own configuration: the defaults for :data:`ENV_ID`, the presets
    of :mod:`gustenv.envs.presets` (the reference section, its flight condition and reward)
    for the elastic tasks; the ``randomization`` key is not a field and is left out
    (:func:`build_randomization`).
    """
    from gustenv.envs.config import GustEnvConfig

    settings: dict[str, Any] = {}
    gusts: dict[str, Any] = {}
    for where, layer in layers:
        check_env_keys(layer, where)
        for key, value in layer.items():
            if key == RANDOMIZATION_KEY:
                continue
            if key == "gusts":
                gusts.update(value or {})
            elif key == "structure" and isinstance(value, dict):
                # a section written by config_to_dict (config.yaml of a run)
                from gustenv.aeroelastic.section import TypicalSection

                settings[key] = TypicalSection(**value)
            else:
                settings[key] = _tuples(value)
    # the two episode lengths are alternatives: the one given replaces the preset's other
    if "episode_steps" in settings and "episode_duration" not in settings:
        settings["episode_duration"] = None
    if "episode_duration" in settings and "episode_steps" not in settings:
        settings["episode_steps"] = None
    where = " + ".join(w for w, layer in layers if layer) or "defaults"
    preset = _preset(env_id)
    try:
        if gusts:  # merged field by field into the preset's distribution
            settings["gusts"] = dataclasses.replace(
                preset().gusts, **{k: _tuples(v) for k, v in gusts.items()}
            )
        config = preset(**settings)
        assert isinstance(config, GustEnvConfig)
        return config
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{where}: invalid environment setting: {exc}") from None


def _preset(env_id: str):
    from gustenv.envs.config import GustEnvConfig
    from gustenv.envs.presets import aeroelastic_config, flutter_suppression_config

    if env_id not in ENV_IDS:
        raise ConfigError(f"env id must be one of {list(ENV_IDS)}, got {env_id!r}")
    return {
        ENV_IDS[0]: lambda **kw: GustEnvConfig.resolve(None, kw),
        ENV_IDS[1]: aeroelastic_config,
        ENV_IDS[2]: flutter_suppression_config,
    }[env_id]


def build_randomization(layers: list[tuple[str, dict[str, Any]]]):
    """The :class:`~gustenv.envs.DomainRandomization` of the env layers (the last one's), or None.

    Raises
    ------
    ConfigError
        For an unknown field or a bad value (the layer named).
    """
    from gustenv.envs.randomization import DomainRandomization

    found = None
    for where, layer in layers:
        if RANDOMIZATION_KEY in layer:
            try:
                found = DomainRandomization.from_dict(layer[RANDOMIZATION_KEY] or {})
            except ValueError as exc:
                raise ConfigError(f"{where}: {RANDOMIZATION_KEY}: {exc}") from None
    return found


def split_mach_list(
    layers: list[tuple[str, dict[str, Any]]], env_id: str = ENV_ID
) -> tuple[list[tuple[str, dict[str, Any]]], list[float] | None]:
    """Take a list of Mach numbers out of the env layers (the last layer giving ``mach`` wins).

    ``mach: [0.3, 0.5, 0.7]`` trains on several flight conditions: the sub-environments are
    split into one block per Mach number (:class:`gustenv.envs.sb3.GustAlleviationSB3VecEnv`
    with ``configs``), and the evaluation runs one sub-environment per Mach number. The
    returned layers hold the first Mach number (so that they build a valid GustEnvConfig).
    """
    machs = None
    out = []
    for where, layer in layers:
        layer = dict(layer)
        if "mach" in layer:
            value = layer["mach"]
            if isinstance(value, list):
                if not value or not all(
                    isinstance(m, (int, float)) and not isinstance(m, bool) for m in value
                ):
                    raise ConfigError(
                        f"{where}: mach must be a number or a non-empty list of numbers, "
                        f"got {value!r}"
                    )
                machs = [float(m) for m in value]
                layer["mach"] = machs[0]
            else:
                machs = None
        out.append((where, layer))
    if machs:
        for m in machs:  # each one a valid flight condition
            build_env_config([*out, ("mach list", {"mach": m})], env_id)
    return out, machs


def config_to_dict(config) -> dict[str, Any]:
    """A GustEnvConfig as plain YAML-able data (tuples as lists)."""

    def plain(value):
        if isinstance(value, (tuple, list)):
            return [plain(v) for v in value]
        if isinstance(value, dict):
            return {k: plain(v) for k, v in value.items()}
        if isinstance(value, (np.floating, np.integer)):
            return value.item()
        return value

    return plain(dataclasses.asdict(config))


# ---------------------------------------------------------------------- files
def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: permissions of a new file under the process umask (what open() gives)
_FILE_MODE = 0o666 & ~_umask()


def _atomic(path: Path, write) -> Path:
    """``write(tmp_path)`` into a unique temporary beside ``path``, then move it into place.

    The temporary ends in ``.tmp`` (so that SB3's savers add no suffix of their own); a kill
    leaves the previous file (or none), never a partial one.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        os.chmod(tmp, _FILE_MODE)  # mkstemp makes 0600; give what open() would
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


def _write_text(path: Path, text: str) -> Path:
    return _atomic(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with Path(path).open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# ---------------------------------------------------------------------- the run folder
class RunFolderError(ConfigError):
    """``--out`` holds a run that this command must not overwrite or mix with (exit code 2)."""


def _run_files(out: Path) -> list[Path]:
    """What an earlier run left in ``out`` (files and folders this script writes)."""
    found = [out / name for name in RUN_FILES if (out / name).is_file()]
    found += [
        out / name for name in RUN_DIRS if (out / name).is_dir() and any((out / name).iterdir())
    ]
    return found


def _read_config(out: Path) -> dict[str, Any] | None:
    try:
        with (out / "config.yaml").open(encoding="utf-8") as handle:
            data = yaml.safe_load(handle)
    except (OSError, yaml.YAMLError):
        return None
    return data if isinstance(data, dict) else None


def _describe_run(config: dict[str, Any] | None) -> str:
    if config is None:
        return "a training run (no readable config.yaml)"
    status = config.get("status", "finished")
    return (
        f"a {status} training run ({config.get('algo')}, seed {config.get('seed')}, "
        f"{config.get('num_timesteps')} of {config.get('timesteps')} steps)"
    )


def prepare_run_folder(out: Path, resume: bool, overwrite: bool, settings: dict[str, Any]) -> str:
    """Check ``--out`` before anything is built; returns a line saying what was done.

    A folder holding an earlier run is refused unless ``resume`` (the run must have the same
    :data:`RESUME_KEYS` settings) or ``overwrite`` (its files, :data:`RUN_FILES` and
    :data:`RUN_DIRS`, are removed; nothing else is).

    Raises
    ------
    RunFolderError
        Naming ``--resume`` / ``--overwrite`` and, for ``resume``, the settings that differ.
    """
    if resume and overwrite:
        raise RunFolderError("--resume and --overwrite exclude each other")
    if out.exists() and not out.is_dir():
        raise RunFolderError(f"--out {out} exists and is not a folder")
    found = _run_files(out) if out.is_dir() else []
    note = f"new run in {out}"
    if found and overwrite:
        for path in found:
            if path.is_dir():
                shutil.rmtree(path)
            else:
                path.unlink()
        note = f"--overwrite: removed the earlier run in {out} ({', '.join(p.name for p in found)})"
    elif found and resume:
        config = _read_config(out)
        if config is None:
            raise RunFolderError(
                f"--resume: {out} has no readable config.yaml, so its checkpoints cannot be "
                "checked against this run's settings; use --overwrite or another --out"
            )
        differ = [k for k in RESUME_KEYS if _plain_yaml(config.get(k)) != _plain_yaml(settings[k])]
        if differ:
            shown = "; ".join(f"{k}: {config.get(k)!r} -> {settings[k]!r}" for k in differ)
            raise RunFolderError(
                f"--resume: the run in {out} has other settings ({shown[:400]}); resume with its "
                "settings, or use --overwrite or another --out"
            )
        note = f"--resume: continuing {_describe_run(config)} in {out}"
    elif found:
        raise RunFolderError(
            f"--out {out} holds {_describe_run(_read_config(out))}; add --resume to continue it "
            "or --overwrite to replace it, or choose another --out"
        )
    elif resume:
        note = f"--resume: no earlier run in {out}; starting afresh"
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = _write_text(out / ".write-check", "")
        probe.unlink()
    except OSError as exc:
        raise RunFolderError(f"--out {out} is not writable: {exc.strerror or exc}") from None
    return note


def _plain_yaml(value: Any) -> Any:
    """A value as it reads back from YAML (tuples as lists), for comparisons."""
    return yaml.safe_load(yaml.safe_dump(value))


# ---------------------------------------------------------------------- checkpoints
def _checkpoint_paths(folder: Path, steps: int) -> dict[str, Path]:
    return {
        "model": folder / f"{CHECKPOINT_PREFIX}_{steps}_steps.zip",
        "vecnormalize": folder / f"{CHECKPOINT_PREFIX}_vecnormalize_{steps}_steps.pkl",
        "replay_buffer": folder / f"{CHECKPOINT_PREFIX}_replay_buffer_{steps}_steps.pkl",
        "marker": folder / f"{CHECKPOINT_PREFIX}_{steps}_steps.json",
    }


def save_checkpoint(model, folder: Path, *, algo: str, seed: int, normalize: bool) -> int:
    """Write a complete checkpoint at ``model.num_timesteps``; returns the steps.

    Model, VecNormalize statistics and (off-policy) replay buffer are each written atomically;
    the marker ``rl_model_<N>_steps.json`` (sizes and SHA-256 of the files) is written last, so a
    checkpoint without a marker, or whose files do not match it, is incomplete and never used.
    """
    steps = int(model.num_timesteps)
    paths = _checkpoint_paths(folder, steps)
    members = {"model": paths["model"]}
    _atomic(paths["model"], lambda tmp: model.save(tmp))
    if normalize:
        _atomic(paths["vecnormalize"], lambda tmp: model.get_vec_normalize_env().save(tmp))
        members["vecnormalize"] = paths["vecnormalize"]
    if algo in OFF_POLICY:
        _atomic(paths["replay_buffer"], lambda tmp: model.save_replay_buffer(tmp))
        members["replay_buffer"] = paths["replay_buffer"]
    marker = {
        "num_timesteps": steps,
        "algo": algo,
        "seed": seed,
        "files": {
            k: {"name": p.name, "bytes": p.stat().st_size, "sha256": _sha256(p)}
            for k, p in members.items()
        },
    }
    _write_text(paths["marker"], json.dumps(marker, indent=1) + "\n")
    return steps


def _checkpoint_steps(folder: Path) -> list[int]:
    """Steps of the checkpoint models in ``folder``, newest first."""
    steps = set()
    for path in folder.glob(f"{CHECKPOINT_PREFIX}_*_steps.zip"):
        match = re.fullmatch(rf"{CHECKPOINT_PREFIX}_(\d+)_steps\.zip", path.name)
        if match:
            steps.add(int(match.group(1)))
    return sorted(steps, reverse=True)


def checkpoint_problem(
    folder: Path, steps: int, *, algo: str, seed: int, normalize: bool, markers: bool
) -> str | None:
    """Why the checkpoint at ``steps`` cannot be used (None if its files are complete).

    With ``markers`` (the run has written marked checkpoints) a checkpoint needs its marker and
    files of the recorded sizes and digests; without (a run of an older train.py), the files it
    needs must exist. Loading them is the final check (:func:`load_checkpoint`).
    """
    paths = _checkpoint_paths(folder, steps)
    needed = ["model"] + (["vecnormalize"] if normalize else [])
    needed += ["replay_buffer"] if algo in OFF_POLICY else []
    if not markers:
        missing = [paths[k].name for k in needed if not paths[k].is_file()]
        return f"missing {', '.join(missing)}" if missing else None
    if not paths["marker"].is_file():
        return "no completion marker (the write was interrupted)"
    try:
        marker = json.loads(paths["marker"].read_text(encoding="utf-8"))
        files = marker["files"]
    except (OSError, ValueError, KeyError, TypeError):
        return "unreadable completion marker"
    if marker.get("algo") != algo or marker.get("seed") != seed:
        return f"written by another run ({marker.get('algo')}, seed {marker.get('seed')})"
    for key in needed:
        entry = files.get(key)
        path = paths[key]
        if entry is None or not path.is_file():
            return f"missing {path.name}"
        if path.stat().st_size != entry.get("bytes") or _sha256(path) != entry.get("sha256"):
            return f"{path.name} is damaged (size or SHA-256 differs from its marker)"
    return None


def _cleanup_partial(folder: Path) -> None:
    """Remove temporaries of interrupted checkpoint writes."""
    for path in folder.glob(f".{CHECKPOINT_PREFIX}_*.tmp"):
        path.unlink(missing_ok=True)


# ---------------------------------------------------------------------- callbacks
def _callbacks():
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList, EvalCallback

    class TqdmProgress(BaseCallback):
        """A progress bar over the run's env steps: from the start step to the final one."""

        def __init__(self, start: int, total: int):
            super().__init__()
            self.start, self.total = start, total
            self.bar = None

        def _on_training_start(self) -> None:
            from tqdm.auto import tqdm

            self.bar = tqdm(
                total=self.total,
                initial=self.start,
                unit="step",
                desc="train",
                dynamic_ncols=True,
            )
            self._last = self.num_timesteps

        def _on_step(self) -> bool:
            self.bar.update(self.num_timesteps - self._last)
            self._last = self.num_timesteps
            return True

        def _on_training_end(self) -> None:
            if self.bar is not None:
                self.bar.n = self.model.num_timesteps  # an interrupt uncounts the last step
                self.bar.refresh()
                self.bar.close()

    class TrainLog(BaseCallback):
        """Appends a row to train_log.csv after each evaluation (run by EvalCallback)."""

        def __init__(self, path: Path, start_timesteps: int, wall_offset: float):
            super().__init__()
            self.path = path
            self.start_timesteps = start_timesteps
            self.wall_offset = wall_offset
            self.t0 = time.perf_counter()
            self.last_logged = _logged_steps(path)

        def _on_step(self) -> bool:
            parent = self.parent
            self.write(*_eval_stats(parent))
            return True

        def write(self, mean: float, std: float = float("nan")) -> None:
            elapsed = time.perf_counter() - self.t0
            steps = self.num_timesteps - self.start_timesteps
            rate = steps / elapsed if elapsed > 0 else float("nan")
            new = not self.path.exists()
            with self.path.open("a", newline="") as handle:
                writer = csv.writer(handle)
                if new:
                    writer.writerow(LOG_COLUMNS)
                writer.writerow(
                    [
                        self.num_timesteps,
                        f"{self.wall_offset + elapsed:.3f}",
                        f"{rate:.1f}",
                        f"{float(mean):.6g}",
                        f"{float(std):.6g}",
                    ]
                )
            self.last_logged = self.num_timesteps

    class Checkpoints(BaseCallback):
        """Complete checkpoints (:func:`save_checkpoint`) every ``freq`` env steps.

        A checkpoint is written at the start of the rollout after the step count passed a
        multiple of ``freq``: there every counted step has been trained on (PPO, A2C: the
        rollout and its update) or stored in the replay buffer (SAC, TD3, DDPG: SB3 stores a
        step's transition only after the callbacks' ``on_step``), so that nothing the count
        includes is missing from the checkpoint.
        """

        def __init__(self, folder: Path, freq: int, start: int, **what):
            super().__init__()
            self.folder, self.freq, self.what = folder, freq, what
            self.next = (start // freq + 1) * freq if freq > 0 else None
            self.due = False

        def _on_step(self) -> bool:
            if self.next is not None and self.num_timesteps >= self.next:
                self.due = True
            return True

        def _on_rollout_start(self) -> None:
            if self.due:
                steps = save_checkpoint(self.model, self.folder, **self.what)
                self.next = (steps // self.freq + 1) * self.freq
                self.due = False

    class SafeEval(EvalCallback):
        """EvalCallback that replaces ``eval/evaluations.npz`` and ``best_model.zip`` atomically
        and continues the evaluations of a resumed run instead of starting them anew."""

        def __init__(self, *args, out: Path, **kwargs):
            super().__init__(
                *args,
                log_path=str(out / "eval" / ".staging"),
                best_model_save_path=str(out / "eval" / ".staging"),
                **kwargs,
            )
            self.out = out
            self.staging = out / "eval" / ".staging"

        def _on_step(self) -> bool:
            result = super()._on_step()
            staged = self.staging / "evaluations.npz"
            if staged.is_file():
                os.replace(staged, self.out / "eval" / "evaluations.npz")
            best = self.staging / "best_model.zip"
            if best.is_file():
                os.replace(best, self.out / "best_model.zip")
            return result

        def restore(self, timesteps, results, lengths) -> None:
            self.evaluations_timesteps = [int(t) for t in timesteps]
            self.evaluations_results = [list(map(float, r)) for r in results]
            self.evaluations_length = [list(map(int, n)) for n in lengths]
            if self.evaluations_results:
                means = [float(np.mean(r)) for r in self.evaluations_results]
                self.best_mean_reward = max(means)

    class StopOnInterrupt(CallbackList):
        """Runs the callbacks; after an interrupt request, ends training at the next rollout start.

        That is after the current rollout and its update (PPO, A2C) or after the current vector
        step and its gradient steps (SAC, TD3, DDPG: a rollout is ``train_freq`` steps). SB3 has
        taken one more vector step when the callbacks learn of it; that step is neither stored
        nor trained on, so it is uncounted, and the model's step count is what it learned from.
        """

        def __init__(self, callbacks, stop):
            super().__init__(callbacks)
            self.stop = stop
            self.fresh = False
            self.stopped = False

        def _on_rollout_start(self) -> None:
            self.fresh = True
            super()._on_rollout_start()

        def _on_step(self) -> bool:
            if self.fresh and self.stop.requested:
                self.model.num_timesteps -= self.model.get_env().num_envs
                self.stopped = True
                return False
            self.fresh = False
            return super()._on_step()

    return TqdmProgress, TrainLog, Checkpoints, SafeEval, StopOnInterrupt


class InterruptRequest:
    """SIGINT / SIGTERM handler for the training loop: the first signal asks for a clean stop,
    a second one stops at once (KeyboardInterrupt)."""

    def __init__(self):
        self.requested = False
        self.signal_name = ""
        self._previous: dict[int, Any] = {}

    def _handle(self, signum, frame) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        self.signal_name = signal.Signals(signum).name
        print(
            f"\ntrain.py: {self.signal_name}: stopping after the current rollout and update, "
            "then saving the model, config and a checkpoint (again to stop at once, unsaved)",
            file=sys.stderr,
            flush=True,
        )

    def __enter__(self) -> InterruptRequest:
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                self._previous[sig] = signal.signal(sig, self._handle)
            except ValueError:  # not the main thread: no handler, default behaviour
                pass
        return self

    def __exit__(self, *exc) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)


# ---------------------------------------------------------------------- helpers
def _eval_stats(eval_callback) -> tuple[float, float]:
    """Mean and standard deviation of the last evaluation's episode rewards (NaN if none)."""
    results = getattr(eval_callback, "evaluations_results", None)
    if not results:
        return float("nan"), float("nan")
    last = np.asarray(results[-1], dtype=float)
    return float(last.mean()), float(last.std())


def _log_rows(log: Path) -> list[dict[str, str]]:
    """Valid rows of train_log.csv (a row cut short by a kill is left out)."""
    if not log.is_file():
        return []
    rows = []
    with log.open(newline="") as handle:
        for row in csv.DictReader(handle):
            try:
                int(row["timesteps"])
                float(row["wall_time_s"])
            except (KeyError, TypeError, ValueError):
                continue
            rows.append(row)
    return rows


def _logged_steps(log: Path) -> int | None:
    rows = _log_rows(log)
    return int(rows[-1]["timesteps"]) if rows else None


def _last_wall_time(log: Path) -> float:
    rows = _log_rows(log)
    return float(rows[-1]["wall_time_s"]) if rows else 0.0


def _trim_log(log: Path, steps: int) -> int:
    """Keep the rows of train_log.csv up to ``steps`` (those after it belong to discarded
    training); returns the number of rows removed."""
    if not log.is_file():
        return 0
    rows = _log_rows(log)
    keep = [r for r in rows if int(r["timesteps"]) <= steps]
    with log.open(newline="") as handle:
        n_lines = sum(1 for _ in handle) - 1
    if len(keep) == n_lines:
        return 0

    def write(tmp):
        with open(tmp, "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=LOG_COLUMNS, extrasaction="ignore")
            writer.writeheader()
            writer.writerows(keep)

    _atomic(log, write)
    return n_lines - len(keep)


def _restore_evaluations(out: Path, steps: int, episodes: int, eval_callback) -> str | None:
    """Continue ``eval/evaluations.npz`` of the run (entries up to ``steps``); a note or None.

    A file that cannot be continued (unreadable, or another number of episodes per evaluation)
    is moved aside, never overwritten.
    """
    path = out / "eval" / "evaluations.npz"
    if not path.is_file():
        return None
    aside = path.with_name(f"evaluations_until_{steps}.npz")
    try:
        with np.load(path) as f:
            timesteps, results, lengths = f["timesteps"], f["results"], f["ep_lengths"]
        keep = timesteps <= steps
        results, lengths = results[keep], lengths[keep]
        if results.size and results.shape[1] != episodes:
            os.replace(path, aside)
            return (
                f"eval/evaluations.npz has {results.shape[1]} episodes per evaluation, this run "
                f"{episodes}: moved to {aside.name}, a new one is started"
            )
    except Exception as exc:  # noqa: BLE001 - any damage: keep the file, start a new one
        os.replace(path, aside)
        return f"eval/evaluations.npz cannot be read ({exc}): moved to {aside.name}"
    eval_callback.restore(timesteps[keep], results, lengths)
    return None


def _final_evaluation(eval_callback) -> None:
    """Run the evaluation callback once more now (it evaluates when its call count is a
    multiple of its ``eval_freq``), so that the log and ``evaluations.npz`` end at the final
    model."""
    freq = eval_callback.eval_freq
    eval_callback.n_calls = (eval_callback.n_calls // freq + 1) * freq - 1
    eval_callback.on_step()


def _action_noise(hyper: dict[str, Any], n_act: int):
    from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

    kind = hyper.pop("noise_type", None)
    std = float(hyper.pop("noise_std", 0.1))
    if kind is None:
        return None
    cls = NormalActionNoise if kind == "normal" else OrnsteinUhlenbeckActionNoise
    return cls(mean=np.zeros(n_act), sigma=std * np.ones(n_act))


def _final_steps(model, algo: str, start: int, target: int, n_envs: int) -> int:
    """The step count SB3 ends at: it trains in whole rollouts (PPO, A2C: ``n_steps`` per env)
    or whole vector steps of ``train_freq`` (SAC, TD3, DDPG), until the count reaches ``target``.
    """
    remaining = target - start
    if remaining <= 0:
        return start
    if algo in OFF_POLICY:
        freq = getattr(model, "train_freq", None)
        unit = getattr(getattr(freq, "unit", None), "value", "step")
        chunk = n_envs * (int(freq.frequency) if freq is not None and unit == "step" else 1)
    else:
        chunk = n_envs * int(model.n_steps)
    return start + math.ceil(remaining / chunk) * chunk


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    from gustenv.cli import HelpFormatter

    p = argparse.ArgumentParser(
        prog="agents/train.py",
        description="Train a Stable-Baselines3 agent on a gustenv env (the config file's env id).",
        formatter_class=HelpFormatter,
    )
    p.add_argument("--algo", required=True, choices=ALGORITHMS, help="SB3 algorithm")
    p.add_argument("--config", required=True, type=Path, help="hyperparameter YAML (zoo layout)")
    p.add_argument(
        "--env-config",
        type=Path,
        default=None,
        help="env YAML (GustEnvConfig fields; default: none)",
    )
    p.add_argument(
        "--timesteps",
        type=int,
        default=None,
        help="total env steps (default: n_timesteps of --config)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed")
    p.add_argument("--out", required=True, type=Path, help="run folder")
    p.add_argument(
        "--resume",
        action="store_true",
        help="continue the run in --out from its newest complete checkpoint (same settings)",
    )
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the run in --out (its model, logs, evaluations and checkpoints are removed)",
    )
    p.add_argument("--n-envs", type=int, default=None, help="sub-environments (default: file)")
    p.add_argument(
        "--eval-freq", type=int, default=10_000, help="env steps between evaluations (0: none)"
    )
    p.add_argument(
        "--eval-episodes",
        type=int,
        default=12,
        help="episodes per evaluation and Mach number (12: the full validation set)",
    )
    p.add_argument(
        "--checkpoint-freq",
        type=int,
        default=50_000,
        help="env steps between checkpoints (0: end only)",
    )
    p.add_argument("--device", default="cpu", help="torch device")
    p.add_argument(
        "--threads",
        type=int,
        default=1,
        help="torch CPU threads (the networks are small, and more threads make "
        "single-observation calls much slower)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--verbose", type=int, default=0, choices=(0, 1, 2), help="SB3 verbosity")
    args = p.parse_args(argv)
    for name in ("timesteps", "n_envs"):
        value = getattr(args, name)
        if value is not None and value < 1:
            p.error(f"--{name.replace('_', '-')} must be >= 1, got {value}")
    for name in ("eval_freq", "checkpoint_freq"):
        if getattr(args, name) < 0:
            p.error(f"--{name.replace('_', '-')} must be >= 0")
    if args.threads < 1:
        p.error("--threads must be >= 1")
    if args.eval_episodes < 1:
        p.error("--eval-episodes must be >= 1")
    if args.resume and args.overwrite:
        p.error("--resume and --overwrite exclude each other")
    return args


# ---------------------------------------------------------------------- main
def _resolved(args, *, timesteps, n_envs, policy, normalize, policy_kwargs, hyper, config, machs,
              eval_configs, versions, env_id=ENV_ID,
              randomization=None) -> dict[str, Any]:  # fmt: skip
    """The run's settings as written to config.yaml (status and counters are set by the caller)."""
    return {
        "algo": args.algo,
        "env_id": env_id,
        "seed": args.seed,
        "timesteps": timesteps,
        "num_timesteps": 0,
        "status": "running",
        "n_envs": n_envs,
        "device": args.device,
        "policy": policy,
        "normalize": normalize,
        "policy_kwargs": policy_kwargs,
        "hyperparameters": hyper,
        "env_config": config_to_dict(config)
        | ({"mach": machs} if machs else {})
        | ({RANDOMIZATION_KEY: randomization.to_dict()} if randomization is not None else {}),
        "eval": {
            "scenario_set": "validation",
            "freq": args.eval_freq,
            "episodes": args.eval_episodes * len(eval_configs),
            "episodes_per_mach": args.eval_episodes,
            "mach": [c.mach for c in eval_configs],
        },
        "checkpoint_freq": args.checkpoint_freq,
        "sources": {"config": str(args.config), "env_config": str(args.env_config or "")},
        "resumed_from": None,
        "versions": versions,
        "train_wall_time_s": 0.0,
    }


def _write_config(out: Path, resolved: dict[str, Any]) -> None:
    _write_text(out / "config.yaml", yaml.safe_dump(resolved, sort_keys=False))


def _load_checkpoint(
    cls, folder, steps, *, base, normalize, algo, device, tb_log, verbose, frame_stack=1
):
    """Model (and VecNormalize, replay buffer) of one checkpoint; raises if any file is bad."""
    from stable_baselines3.common.vec_env import VecNormalize

    paths = _checkpoint_paths(folder, steps)
    venv = base
    if normalize is not None:
        venv = VecNormalize.load(str(paths["vecnormalize"]), base)
        venv.training = True
    venv = _stack(venv, frame_stack)
    model = cls.load(
        str(paths["model"]), env=venv, device=device, tensorboard_log=tb_log, verbose=verbose
    )
    if algo in OFF_POLICY:
        model.load_replay_buffer(str(paths["replay_buffer"]))
    if int(model.num_timesteps) != steps:
        raise ValueError(f"the model holds {model.num_timesteps} steps, its name says {steps}")
    return model, venv


def _stack(venv, frame_stack: int):
    """``venv`` in SB3's ``VecFrameStack`` of ``frame_stack`` observations (1: as it is)."""
    if frame_stack <= 1:
        return venv
    from stable_baselines3.common.vec_env import VecFrameStack

    return VecFrameStack(venv, frame_stack)


def _resume_model(cls, out: Path, args, *, base, normalize, tb_log, frame_stack=1):
    """The newest checkpoint that is complete and loads; newer unusable ones are removed.

    Returns ``(model, venv, steps, notes)`` or ``(None, None, None, notes)`` if there is none.
    """
    folder = out / "checkpoints"
    _cleanup_partial(folder)
    all_steps = _checkpoint_steps(folder)
    markers = any(_checkpoint_paths(folder, s)["marker"].is_file() for s in all_steps)
    notes, bad = [], []
    for steps in all_steps:
        problem = checkpoint_problem(
            folder,
            steps,
            algo=args.algo,
            seed=args.seed,
            normalize=normalize is not None,
            markers=markers,
        )
        if problem is None:
            try:
                model, venv = _load_checkpoint(
                    cls,
                    folder,
                    steps,
                    base=base,
                    normalize=normalize,
                    algo=args.algo,
                    device=args.device,
                    tb_log=tb_log,
                    verbose=args.verbose,
                    frame_stack=frame_stack,
                )
            except Exception as exc:  # noqa: BLE001 - any damage: try the previous checkpoint
                problem = f"cannot be loaded ({type(exc).__name__}: {str(exc)[:200]})"
        if problem is not None:
            notes.append(f"checkpoint at {steps} steps is unusable: {problem}")
            bad.append(steps)
            continue
        for old in bad:  # newer than the one resumed from, and broken: they would mislead later
            for path in _checkpoint_paths(folder, old).values():
                path.unlink(missing_ok=True)
        if bad:
            notes.append(
                f"falling back to the newest complete checkpoint, at {steps} steps "
                f"(removed the unusable ones at {', '.join(map(str, bad))})"
            )
        return model, venv, steps, notes
    return None, None, None, notes


def train(args: argparse.Namespace) -> int:
    import stable_baselines3
    import torch
    from stable_baselines3.common.utils import set_random_seed
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from gustenv.envs.sb3 import GustAlleviationSB3VecEnv

    hyper = load_hyperparameters(args.config, args.algo)
    env_id = hyperparameter_env_id(args.config)
    where = f"{args.config}: {env_id}"
    env_kwargs = dict(hyper.pop("env_kwargs", None) or {})
    env_file = load_env_overrides(args.env_config)
    layers, machs = split_mach_list(
        [(f"{where}: env_kwargs", env_kwargs), (str(args.env_config), env_file)], env_id
    )
    config = build_env_config(layers, env_id)
    randomization = build_randomization(layers)
    if randomization is not None:
        randomization.check(config)
    if config.scenario_set != "train":
        warnings.warn(
            f"training on scenario_set {config.scenario_set!r}, not 'train'", stacklevel=1
        )
    configs = [dataclasses.replace(config, mach=m) for m in machs] if machs else [config]
    eval_configs = [dataclasses.replace(c, scenario_set="validation") for c in configs]

    n_envs = int(args.n_envs or hyper.pop("n_envs", 1))
    hyper.pop("n_envs", None)
    if n_envs < len(configs):
        raise ConfigError(
            f"n_envs must be at least the number of Mach numbers ({len(configs)}), got {n_envs}"
        )
    file_timesteps = hyper.pop("n_timesteps", None)
    timesteps = int(args.timesteps or file_timesteps or 0)
    if timesteps < 1:
        raise ConfigError(f"{where}: give n_timesteps in the file or --timesteps")
    policy = hyper.pop("policy", "MlpPolicy")
    normalize_text = hyper.pop("normalize", False)
    normalize = parse_normalize(normalize_text, where)
    policy_kwargs_text = hyper.pop("policy_kwargs", None)
    policy_kwargs = parse_policy_kwargs(policy_kwargs_text, where)
    resolved_hyper = {k: (list(v) if isinstance(v, tuple) else v) for k, v in hyper.items()}
    # the zoo's frame_stack: VecFrameStack outside VecNormalize; kept in "hyperparameters" of
    # config.yaml (so that --resume compares it and agents/evaluate.py stacks alike)
    frame_stack = int(hyper.pop("frame_stack", 1))
    for key in ("learning_rate", "clip_range", "clip_range_vf"):
        if key in hyper:
            hyper[key] = _schedule(hyper[key], key, where)
    resolved = _resolved(
        args,
        timesteps=timesteps,
        n_envs=n_envs,
        policy=policy,
        normalize=normalize,
        policy_kwargs=policy_kwargs_text if isinstance(policy_kwargs_text, str) else policy_kwargs,
        hyper=resolved_hyper,
        config=config,
        machs=machs,
        eval_configs=eval_configs,
        env_id=env_id,
        randomization=randomization,
        versions={
            "stable_baselines3": str(stable_baselines3.__version__),
            "torch": str(torch.__version__),
            "numpy": str(np.__version__),
        },
    )

    out: Path = args.out
    print(prepare_run_folder(out, args.resume, args.overwrite, resolved))
    log_path = out / "train_log.csv"

    torch.set_num_threads(args.threads)
    set_random_seed(args.seed)
    if randomization is None:
        base = VecMonitor(GustAlleviationSB3VecEnv(n_envs, configs=configs))
    else:  # one DomainRandomizedEnv per sub-environment (the native vector env shares a ROM)
        from stable_baselines3.common.vec_env import DummyVecEnv

        from gustenv.envs.randomization import DomainRandomizedEnv

        def one(cfg):
            return lambda: DomainRandomizedEnv(cfg, randomization)

        base = VecMonitor(DummyVecEnv([one(configs[i % len(configs)]) for i in range(n_envs)]))
        base.seed(args.seed)
    eval_base = VecMonitor(GustAlleviationSB3VecEnv(len(eval_configs), configs=eval_configs))
    eval_base.seed(args.seed + 10_000)
    cls = _algo_class(args.algo)
    tb_log = None
    try:
        import tensorboard  # noqa: F401

        tb_log = str(out / "tb")
    except ImportError:
        warnings.warn("tensorboard is not installed: no TensorBoard logs", stacklevel=1)

    model = checkpoint = None
    if args.resume:
        model, venv, checkpoint, notes = _resume_model(
            cls, out, args, base=base, normalize=normalize, tb_log=tb_log,
            frame_stack=frame_stack,
        )  # fmt: skip
        for note in notes:
            print(f"train.py: {note}", file=sys.stderr)
        if model is None and _checkpoint_steps(out / "checkpoints"):
            raise RunFolderError(
                f"--resume: no usable checkpoint in {out / 'checkpoints'}; use --overwrite to "
                "start the run again"
            )
        if model is None:
            print(f"train.py: no checkpoint in {out / 'checkpoints'}; starting afresh")
        else:
            # fresh gusts after the restart, reproducible from (seed, checkpoint)
            model.set_random_seed(args.seed + model.num_timesteps)
            print(f"resumed from {_checkpoint_paths(out / 'checkpoints', checkpoint)['model']} "
                  f"at {model.num_timesteps} timesteps")  # fmt: skip
            resolved["resumed_from"] = str(
                _checkpoint_paths(out / "checkpoints", checkpoint)["model"]
            )
    if model is None:
        venv = VecNormalize(base, **normalize) if normalize is not None else base
        venv = _stack(venv, frame_stack)
        noise = _action_noise(hyper, int(np.prod(venv.action_space.shape)))
        if noise is not None:
            hyper["action_noise"] = noise
        try:
            model = cls(
                policy,
                venv,
                seed=args.seed,
                device=args.device,
                tensorboard_log=tb_log,
                verbose=args.verbose,
                policy_kwargs=policy_kwargs or None,
                **hyper,
            )
        except (TypeError, ValueError, AssertionError) as exc:
            raise ConfigError(f"{where}: invalid settings for {args.algo.upper()}: {exc}") from None
    if normalize is not None:
        eval_env = VecNormalize(
            eval_base,
            training=False,
            norm_reward=False,
            **{k: v for k, v in normalize.items() if k not in ("norm_reward",)},
        )
    else:
        eval_env = eval_base
    eval_env = _stack(eval_env, frame_stack)

    start_timesteps = int(model.num_timesteps)
    remaining = timesteps - start_timesteps
    final_steps = _final_steps(model, args.algo, start_timesteps, timesteps, n_envs)
    if final_steps > timesteps:
        print(
            f"train.py: {args.algo.upper()} trains in whole rollouts of {n_envs} envs: the run "
            f"ends at {final_steps} steps (--timesteps {timesteps})"
        )
    removed = _trim_log(log_path, start_timesteps) if args.resume else 0
    if removed:
        print(f"train.py: dropped {removed} train_log.csv row(s) after step {start_timesteps}")
    TqdmProgress, TrainLog, Checkpoints, SafeEval, StopOnInterrupt = _callbacks()
    train_log = TrainLog(
        log_path, start_timesteps, _last_wall_time(log_path) if args.resume else 0.0
    )
    callbacks = []
    eval_callback = None
    if args.eval_freq > 0:
        eval_callback = SafeEval(
            eval_env,
            out=out,
            n_eval_episodes=args.eval_episodes * len(eval_configs),
            eval_freq=max(1, args.eval_freq // n_envs),
            deterministic=True,
            callback_after_eval=train_log,
            verbose=args.verbose,
        )
        eval_callback.n_calls = start_timesteps // n_envs  # the schedule in absolute steps
        if args.resume:
            note = _restore_evaluations(
                out, start_timesteps, args.eval_episodes * len(eval_configs), eval_callback
            )
            if note:
                print(f"train.py: {note}", file=sys.stderr)
        callbacks.append(eval_callback)
    what = {"algo": args.algo, "seed": args.seed, "normalize": normalize is not None}
    callbacks.append(
        Checkpoints(out / "checkpoints", args.checkpoint_freq, start_timesteps, **what)
    )
    if not args.no_progress and remaining > 0:
        callbacks.append(TqdmProgress(start_timesteps, final_steps))
    guard = StopOnInterrupt(callbacks, None)

    resolved["num_timesteps"] = start_timesteps
    _write_config(out, resolved)  # the folder is a run from now on (status "running")
    t0 = time.perf_counter()
    with InterruptRequest() as stop:
        guard.stop = stop
        if remaining > 0:
            model.learn(
                total_timesteps=remaining,
                callback=guard,
                reset_num_timesteps=checkpoint is None,
                tb_log_name=args.algo,
                progress_bar=False,
            )
        else:
            print(f"already at {start_timesteps} >= {timesteps} timesteps: nothing to train")
        wall = time.perf_counter() - t0
        trained = model.num_timesteps - start_timesteps

        # final outputs, and a last checkpoint so that --resume can continue the run
        _atomic(out / "model.zip", lambda tmp: model.save(tmp))
        if normalize is not None:
            _atomic(out / "vecnormalize.pkl", lambda tmp: model.get_vec_normalize_env().save(tmp))
        if trained > 0:
            marker = _checkpoint_paths(out / "checkpoints", int(model.num_timesteps))["marker"]
            if not marker.is_file():
                save_checkpoint(model, out / "checkpoints", **what)
            if train_log.last_logged != model.num_timesteps:
                if eval_callback is not None and not guard.stopped:
                    _final_evaluation(eval_callback)  # the curve ends at the final model
                else:  # one row per step count, without an evaluation it did not have
                    train_log.num_timesteps = model.num_timesteps
                    train_log.write(float("nan"))
        interrupted = guard.stopped or stop.requested
        resolved["num_timesteps"] = int(model.num_timesteps)
        resolved["status"] = "interrupted" if guard.stopped else "finished"
        resolved["train_wall_time_s"] = round(wall, 3)
        _write_config(out, resolved)

    rate = trained / wall if wall > 0 else float("nan")
    print(
        f"trained {trained} env steps in {wall:.1f} s: throughput {rate:.0f} env steps/s "
        f"({args.algo}, {n_envs} envs, {args.device}); total {model.num_timesteps}"
    )
    print(f"wrote {out / 'model.zip'}")
    venv.close()
    eval_env.close()
    if interrupted:
        print(
            f"train.py: interrupted ({stop.signal_name}) at {model.num_timesteps} of {timesteps} "
            f"steps; model, config and a checkpoint are saved; continue with --resume",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    return 0


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit code (2 for a bad configuration or run folder,
    130 after an interrupt)."""
    args = parse_args(argv)
    try:
        return train(args)
    except ConfigError as exc:
        print(f"train.py: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            "train.py: interrupted at once; nothing saved since the last checkpoint "
            "(continue with --resume)",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
