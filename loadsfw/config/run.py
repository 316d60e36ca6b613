"""The run configuration: a YAML file validated into typed objects.

Layout (every key is documented in ``docs/config.md``)::

    loadsfw: 1                     # config format version
    name: d150-demo
    plugins: [my_plugin.py]        # extra plugin modules (file paths or module names)
    aircraft: {file: aircraft.xml, reader: cpacs, options: {}, design_masses: {...}}
    structure: {method: box-beam, options: {...}}     # or the short form: structure: box-beam
    masses: standard
    aero: vlm-dlm
    cases: far25
    solvers: {trim: trim, gust: {method: gust, options: {...}}}
    recovery: fsm
    selection: [envelope-1d, convex-hull-2d]
    sizing: fully-stressed
    loop: {max_iterations: 10, abs_tol: 1.0, rel_tol: 0.001}
    executor: {method: local, options: {workers: 2}}
    output: {dir: out, store: null, retain: final}

Method options are validated by the chosen plugin's ``Options`` dataclass. A method that
is planned but not implemented yet is recorded in :attr:`RunConfig.missing`; ``loadsfw
run`` stops before that stage.
"""
from __future__ import annotations

import dataclasses
import hashlib
from pathlib import Path
from typing import Any, Literal

import yaml

from ..errors import ConfigError, LoadsfwError, MissingCapability, PluginError
from ..registry import Registry
from . import yamlsrc
from .schema import Context, build, convert
from .yamlsrc import Source, line_of, mapping_items

FORMAT_VERSION = 1


@dataclasses.dataclass(frozen=True)
class MethodConfig:
    """A chosen method and its validated options."""

    family: str
    method: str
    options: Any
    line: int | None = None
    available: bool = True      # False: a planned built-in not implemented yet


@dataclasses.dataclass(frozen=True)
class DesignMassesConfig:
    """Design masses (kg) for aircraft files that have none (the D150 CPACS file)."""

    mtom: float = dataclasses.field(metadata={"gt": 0, "doc": "maximum take-off mass, kg"})
    mzfm: float = dataclasses.field(metadata={"gt": 0, "doc": "maximum zero-fuel mass, kg"})
    mlm: float = dataclasses.field(metadata={"gt": 0, "doc": "maximum landing mass, kg"})
    oem: float = dataclasses.field(metadata={"gt": 0, "doc": "operating empty mass, kg"})
    fuel_capacity: float | None = dataclasses.field(default=None, metadata={"gt": 0})

    def __post_init__(self) -> None:
        if not self.oem < self.mzfm <= self.mtom:
            raise ValueError(f"expected oem < mzfm <= mtom, got oem {self.oem}, "
                             f"mzfm {self.mzfm}, mtom {self.mtom}")
        if not self.mzfm <= self.mlm <= self.mtom:
            raise ValueError(f"expected mzfm <= mlm <= mtom, got mlm {self.mlm}")


@dataclasses.dataclass(frozen=True)
class LoopConfig:
    """The loads–sizing loop's convergence test on the wing mass."""

    max_iterations: int = dataclasses.field(default=10, metadata={"min": 1, "max": 1000})
    # both > 0: the test is strict (|Δm| < abs_tol), a zero tolerance could never be met
    abs_tol: float = dataclasses.field(default=1.0, metadata={"gt": 0, "doc": "kg"})
    rel_tol: float = dataclasses.field(default=1e-3, metadata={"gt": 0, "lt": 1})
    component: str = dataclasses.field(default="wing", metadata={"nonempty": True})
    initial: Literal["config", "rigid-estimate"] = dataclasses.field(
        default="config", metadata={
            "doc": "the structure iteration 0 starts from: the structural model's initial "
                   "sizing ('config'), or that sizing resized fully-stressed for the rigid "
                   "aircraft's balanced maneuver and gust loads first ('rigid-estimate', "
                   "docs/loop.md)"})
    initial_iterations: int = dataclasses.field(default=4, metadata={
        "min": 1, "max": 100,
        "doc": "rigid-estimate passes at most (each: rigid trims → sizing)"})
    initial_rel_tol: float = dataclasses.field(default=0.01, metadata={
        "gt": 0, "lt": 1,
        "doc": "the estimate ends when a pass changes the mass by less than this fraction "
               "(it is a start point: the flexible loads move the mass by more)"})
    figures: bool = dataclasses.field(default=True, metadata={
        "doc": "write the sizing distributions of every iteration and the convergence "
               "history as PNG files under the run's output folder"})
    aic_cache: bool = dataclasses.field(default=True, metadata={
        "doc": "keep the AICs (structure-independent) in OUTPUT/cache/aic between "
               "iterations, workers and runs"})
    aic_cache_max_gb: float | None = dataclasses.field(default=None, metadata={
        "gt": 0,
        "doc": "size limit of OUTPUT/cache/aic in GB (1e9 bytes; null: no limit): tables "
               "not used since the run started are evicted least recently used first; "
               "when only the run's own tables are left, a new table is computed without "
               "being stored (docs/loop.md)"})


@dataclasses.dataclass(frozen=True)
class OutputConfig:
    """Where results go: SQLite store in ``dir`` unless ``store`` is an SQLAlchemy URL."""

    dir: Path = Path("loadsfw-out")
    store: str | None = None
    retain: Literal["all", "final", "critical"] = dataclasses.field(default="final", metadata={
        "doc": "the HDF5 arrays (P_a, time histories) kept of each case once its iteration "
               "is finished: 'all' of every iteration; 'final' (default) every case of the "
               "run's last iteration and the critical cases of earlier ones; 'critical' the "
               "critical cases of every iteration. SQL rows, cut loads and envelopes always "
               "stay (docs/loop.md)"})


@dataclasses.dataclass(frozen=True)
class AircraftConfig:
    file: Path
    reader: MethodConfig
    design_masses: DesignMassesConfig | None = None


@dataclasses.dataclass(frozen=True)
class RunConfig:
    """A validated run configuration."""

    path: Path | None
    text: str
    name: str
    description: str
    plugins: tuple[str, ...]
    aircraft: AircraftConfig
    structure: MethodConfig | None
    masses: MethodConfig | None
    aero: MethodConfig | None
    cases: MethodConfig | None
    solvers: dict[str, MethodConfig]
    recovery: MethodConfig | None
    selection: tuple[MethodConfig, ...]
    sizing: MethodConfig | None
    loop: LoopConfig
    executor: MethodConfig
    output: OutputConfig
    registry: Registry = dataclasses.field(repr=False, compare=False)

    @property
    def hash(self) -> str:
        return hashlib.sha256(self.text.encode()).hexdigest()

    @property
    def base_dir(self) -> Path:
        return self.path.parent if self.path is not None else Path.cwd()

    def missing(self) -> list[MethodConfig]:
        """Chosen methods that are planned but not implemented in this version."""
        chosen = [self.aircraft.reader, self.structure, self.masses, self.aero, self.cases,
                  *self.solvers.values(), self.recovery, *self.selection, self.sizing,
                  self.executor]
        return [m for m in chosen if m is not None and not m.available]

    def instantiate(self, mc: MethodConfig):
        """An instance of the chosen method with its options."""
        if not mc.available:
            self.registry.entry(mc.family, mc.method)  # raises MissingCapability
        return self.registry.get(mc.family, mc.method)(mc.options)

    def with_overrides(self, *, out_dir: Path | None = None, executor: str | None = None,
                       workers: int | None = None) -> RunConfig:
        """CLI overrides (``--out``, ``--executor``, ``--workers``)."""
        cfg = self
        if out_dir is not None:
            cfg = dataclasses.replace(cfg, output=dataclasses.replace(cfg.output, dir=out_dir))
        if executor is not None or workers is not None:
            name = executor or cfg.executor.method
            klass = cfg.registry.get("executor", name)
            opts = cfg.executor.options if name == cfg.executor.method else klass.Options()
            if workers is not None:
                if "workers" not in {f.name for f in dataclasses.fields(opts)}:
                    raise PluginError(f"executor {name!r} has no 'workers' option")
                if workers < 1:
                    raise ConfigError(f"--workers must be >= 1, got {workers}")
                opts = dataclasses.replace(opts, workers=workers)
            cfg = dataclasses.replace(cfg, executor=MethodConfig("executor", name, opts))
        return cfg


_TOP_KEYS = ("loadsfw", "name", "description", "plugins", "aircraft", "structure", "masses",
             "aero", "cases", "solvers", "recovery", "selection", "sizing", "loop", "executor",
             "output")


def load(path: str | Path, registry: Registry | None = None) -> RunConfig:
    """Read and validate a run config file."""
    return validate_source(yamlsrc.read(Path(path)), registry)


def loads(text: str, base_dir: Path | None = None, registry: Registry | None = None) -> RunConfig:
    """Validate config text (relative paths against ``base_dir``, default the cwd)."""
    path = None if base_dir is None else (Path(base_dir) / "<config>.yaml")
    src = yamlsrc.parse(text, path)
    return validate_source(src, registry)


def validate_source(src: Source, registry: Registry | None = None) -> RunConfig:
    ctx = Context(src)
    root = src.root
    if root is None:
        raise ConfigError("the config file is empty; expected a mapping with at least "
                          "'aircraft'", file=src.label)
    if not isinstance(root, yaml.MappingNode):
        raise ctx.error(root, "", "expected a mapping of sections at the top level")
    nodes: dict[str, tuple] = {}
    for key, knode, vnode in mapping_items(root, src, ""):
        if key not in _TOP_KEYS:
            import difflib
            hint = difflib.get_close_matches(key, _TOP_KEYS, 1)
            extra = f" (did you mean {hint[0]!r}?)" if hint else ""
            raise ctx.error(knode, key, f"unknown section{extra}; sections: "
                                        f"{', '.join(_TOP_KEYS)}")
        nodes[key] = (knode, vnode)
    get = lambda k: nodes.get(k, (None, None))[1]  # noqa: E731

    version = convert(int, get("loadsfw"), ctx, "loadsfw", {}) if "loadsfw" in nodes else 1
    if version != FORMAT_VERSION:
        raise ctx.error(get("loadsfw"), "loadsfw", f"config format version {version} is not "
                                                   f"supported; expected {FORMAT_VERSION}")
    name = convert(str, get("name"), ctx, "name", {"nonempty": True}) if "name" in nodes else (
        src.path.stem if src.path else "run")
    description = convert(str, get("description"), ctx, "description", {}) \
        if "description" in nodes else ""
    plugins = tuple(convert(list[str], get("plugins"), ctx, "plugins", {})) \
        if "plugins" in nodes else ()
    if registry is None:
        try:
            registry = Registry.load(plugins, base_dir=src.base_dir)
        except PluginError as exc:
            raise ctx.error(get("plugins"), "plugins", str(exc)) from None

    def method(key: str, family: str, node, default: str | None = None) -> MethodConfig | None:
        if node is None and default is None:
            return None
        return _method(registry, family, node, ctx, key, default)

    if "aircraft" not in nodes:
        raise ConfigError("missing required section 'aircraft' (the aircraft file to read)",
                          file=src.label)
    aircraft = _aircraft(registry, get("aircraft"), ctx)
    solvers: dict[str, MethodConfig] = {}
    snode = get("solvers")
    if snode is not None:
        if not isinstance(snode, yaml.MappingNode):
            raise ctx.error(snode, "solvers", "expected a mapping of case kind → solver method")
        for kind, _, vnode in mapping_items(snode, src, "solvers"):
            mc = _method(registry, "solver", vnode, ctx, f"solvers.{kind}", None)
            if mc.available and registry.get("solver", mc.method).kind != kind:
                raise ctx.error(vnode, f"solvers.{kind}", f"solver {mc.method!r} solves "
                                f"{registry.get('solver', mc.method).kind!r} cases, not {kind!r}")
            solvers[kind] = mc
    sel_node = get("selection")
    selection: tuple[MethodConfig, ...] = ()
    if sel_node is not None:
        items = sel_node.value if isinstance(sel_node, yaml.SequenceNode) else [sel_node]
        selection = tuple(_method(registry, "selector", n, ctx, f"selection[{i}]", None)
                          for i, n in enumerate(items))
    executor = method("executor", "executor", get("executor"), default="local")
    return RunConfig(
        path=src.path, text=src.text, name=name, description=description, plugins=plugins,
        aircraft=aircraft,
        structure=method("structure", "structure", get("structure")),
        masses=method("masses", "masses", get("masses")),
        aero=method("aero", "aero", get("aero")),
        cases=method("cases", "cases", get("cases")),
        solvers=solvers,
        recovery=method("recovery", "recovery", get("recovery")),
        selection=selection,
        sizing=method("sizing", "sizer", get("sizing")),
        loop=build(LoopConfig, get("loop"), ctx, "loop"),
        executor=executor,
        output=build(OutputConfig, get("output"), ctx, "output"),
        registry=registry,
    )


def _method(registry: Registry, family: str, node, ctx: Context, keypath: str,
            default: str | None) -> MethodConfig:
    """``key: name`` or ``key: {method: name, options: {...}}``."""
    opt_node = None
    if node is None:
        name, name_node = default, None
    elif isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:str":
        name, name_node = node.value, node
    elif isinstance(node, yaml.MappingNode):
        items = {k: (kn, vn) for k, kn, vn in mapping_items(node, ctx.src, keypath)}
        for k, (kn, _) in items.items():
            if k not in ("method", "options"):
                raise ctx.error(kn, f"{keypath}.{k}", "unknown key; allowed keys here: "
                                                      "method, options")
        if "method" not in items:
            if default is None:
                raise ctx.error(node, keypath, "missing required key 'method'; available: "
                                + ", ".join(registry.names(family)))
            name, name_node = default, node
        else:
            name_node = items["method"][1]
            name = convert(str, name_node, ctx, f"{keypath}.method", {"nonempty": True})
        opt_node = items.get("options", (None, None))[1]
    else:
        raise ctx.error(node, keypath, "expected a method name or a mapping with 'method' "
                                       "and 'options'")
    return _resolve(registry, family, name, name_node, opt_node, ctx, keypath)


def _resolve(registry: Registry, family: str, name: str, name_node, opt_node, ctx: Context,
             keypath: str, options_path: str | None = None) -> MethodConfig:
    """Look the method up and validate its options with the plugin's ``Options``."""
    try:
        klass = registry.get(family, name)
    except MissingCapability:
        return MethodConfig(family, name, None, line_of(name_node), available=False)
    except LoadsfwError as exc:
        raise ctx.error(name_node, keypath, str(exc)) from None
    options_path = options_path or f"{keypath}.options"
    options = build(klass.Options, opt_node, ctx, options_path)
    if hasattr(klass, "check_options"):
        try:
            klass.check_options(options)
        except ValueError as exc:
            raise ctx.error(opt_node or name_node, options_path, str(exc)) from None
    return MethodConfig(family, name, options, line_of(name_node))


def _aircraft(registry: Registry, node, ctx: Context) -> AircraftConfig:
    if not isinstance(node, yaml.MappingNode):
        raise ctx.error(node, "aircraft", "expected a mapping with 'file'")
    items = {k: (kn, vn) for k, kn, vn in mapping_items(node, ctx.src, "aircraft")}
    allowed = ("file", "reader", "options", "design_masses")
    for k, (kn, _) in items.items():
        if k not in allowed:
            raise ctx.error(kn, f"aircraft.{k}", f"unknown key; allowed keys here: "
                                                 f"{', '.join(allowed)}")
    if "file" not in items:
        raise ctx.error(node, "aircraft", "missing required key 'file'")
    path = convert(Path, items["file"][1], ctx, "aircraft.file", {"exists": True})
    opt_node = items.get("options", (None, None))[1]
    if "reader" in items:
        name_node = items["reader"][1]
        name = convert(str, name_node, ctx, "aircraft.reader", {"nonempty": True})
    else:  # choose by file type
        name_node = items["file"][1]
        found = [e.name for e in registry.entries("reader") if e.cls.can_read(path)]
        if not found:
            guess = {".xml": "cpacs", ".bdf": "nastran", ".dat": "nastran"}.get(path.suffix)
            if guess and registry.is_missing("reader", guess):
                found = [guess]
            else:
                raise ctx.error(name_node, "aircraft.file",
                                f"no reader recognises {path.name}; name one with "
                                f"'reader:' (available: {', '.join(registry.names('reader'))})")
        name = found[0]
    reader = _resolve(registry, "reader", name, name_node, opt_node, ctx, "aircraft.reader",
                      "aircraft.options")
    dm = build(DesignMassesConfig, items["design_masses"][1], ctx, "aircraft.design_masses") \
        if "design_masses" in items else None
    return AircraftConfig(path, reader, dm)
