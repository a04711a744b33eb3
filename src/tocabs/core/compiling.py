"""How tocabs compiles its kernels, and one line on the ``tocabs`` logger when that takes over a second.

The first run after an install (or after the core's sources changed) compiles the kernels that its
case uses, tens of seconds with nothing else to show (a fresh ``tocabs demo``: 25-30 s of CPU, most of
it compiling, on a 2-core machine, in benchmarks/bench_compile.py and bench_all.py section 9; about 3 s
from the cache); later runs load them from the on-disk cache.
numba announces each compilation that the cache could not serve as a ``numba:compile`` event (a cache
hit sends none), so a listener starts a one-second timer at the first such event of a tocabs kernel
and, if compiling still goes on when it fires, logs "compiling kernels, once ..." at WARNING (the CLI prints it; ``-q``
hides it). The line is logged at most once per process.

:func:`inner` compiles a kernel that only other kernels call: it has no Python entry (numba's wrapper
that unboxes the arguments), and calling it from Python raises TypeError instead of crashing.
:func:`inlined` is an inner kernel whose body numba inlines into each caller.

Shared kernels. numba links the code of every kernel a kernel calls into the caller's and optimises and
emits it again there, so a large kernel costs its LLVM time once per kernel calling it, directly or
through others. A kernel compiled with ``shared=True`` (:func:`inner`, :func:`entry`) is compiled once:
each of its signatures is published under a symbol of its own (:func:`_symbol`, the same in every
process), and the kernels calling it call that symbol, in numba's calling convention, instead of
linking its code (one call that LLVM cannot inline: for kernels far larger than a call). A caller
loaded from the cache first loads, or compiles, the shared kernel it calls (numba's reload_init,
:class:`_Ready`), which defines the symbol before the caller's code is linked to it.

Records by reference. The kernels take the Arrays, Drive and Work records (tocabs.core.arrays; some
110 arrays in all). As namedtuples numba passes them by value, every array a struct of 7 values: each
kernel's signature, every call between kernels and every Python entry handled some 800 scalars, which
made most of the compile time (a fresh demo: 376 s of CPU by value, 219 s by reference, measured one
beside the other). A namedtuple class registered with :func:`record` reaches the kernels
as its compiled twin instead (:func:`compiled`): a :class:`Record` (a numba structref, one pointer)
whose fields reference the namedtuple's own arrays, so kernels read and write ``m.field`` as before and
Python keeps the namedtuple (its fields, ``_replace``). The twin is built by a cached kernel, once per
record (a replaced record is a new record, with a twin of its own); the Arrays' fields are typed
read-only (the model). :func:`entry` compiles a kernel that Python calls: it swaps the registered
records among the arguments for their twins.

Features. A kernel compiles every call in its body, whether or not the case ever takes that branch.
The optional mechanisms (:data:`FEATURES`: seabed contact and anchors, waves, slack links, the
cable's added mass, tow-point velocity jumps, rigid bodies at a free surface) are therefore carried
in the *type* of the model: its field ``features`` is a :class:`Features` (the mechanisms the model
uses, tocabs.core.arrays.used_features), whose numba type (:class:`FeaturesType`) names them. A
kernel calls an optional mechanism through :func:`gated`, which numba resolves while typing the
caller: to the mechanism's kernel where the model's type has the feature, else to a no-op (or a
constant), so a case without it neither types nor compiles that kernel (the kernels keep their run-time
tests, so a model typed with a feature it does not use runs as before). Each feature set is a type
of its own: the kernels taking the model compile once per feature set that runs (and numba's cache
keeps each).

Borrowed arrays. A kernel reading an array from a record (``wk.pos``) takes a reference to it: an atomic
increment of its count there and an atomic decrement where the variable dies (lock-prefixed instructions,
some 20 cycles each), which numba's reference-count pruning removes within a basic block and across simple
branches, not across a loop. :func:`borrowed` is a view of an array holding no reference (its meminfo
null), for kernels that read many arrays per call on short runs (seabed contact at 10 links kept 24
increments and 28 decrements in its code, a tenth of the right-hand side's time); the record keeps the
arrays alive for the call, so a borrowed view must not outlive it (be returned or stored).

Copies. A slice assignment of an array (``a[i:j] = b``) compiles numba's shape check with its error
path (raise_with_shape_context: some 2 s of CPU in each kernel that has one), so the kernels copy
arrays element by element.
"""

from __future__ import annotations

import hashlib
import importlib
import logging
import threading

import llvmlite.binding as ll
import numba
import numpy as np
from numba import _dispatcher
from numba.core import cgutils, errors, event, imputils, types
from numba.core.base import OverloadSelector
from numba.core.extending import NativeValue, intrinsic, models, overload, register_model, typeof_impl, unbox
from numba.core.registry import CPUDispatcher
from numba.experimental import structref

log = logging.getLogger("tocabs")
DELAY = 1.0  # s of compiling before the line is logged
MESSAGE = (
    "compiling kernels, once for the mechanisms this case uses (up to a minute or two; later runs of cases "
    "like it load them from the cache)"
)


class _Notice(event.Listener):
    """Counts nested compilations of tocabs kernels; logs MESSAGE once if one lasts DELAY."""

    def __init__(self) -> None:
        self.depth = 0
        self.timer: threading.Timer | None = None
        self.done = False

    def _fire(self) -> None:
        if self.depth > 0 and not self.done:
            self.done = True
            log.warning(MESSAGE)

    def on_start(self, ev: event.Event) -> None:
        if self.done or not _ours(ev):
            return
        self.depth += 1
        if self.depth == 1:
            self.timer = threading.Timer(DELAY, self._fire)
            self.timer.daemon = True
            self.timer.start()

    def on_end(self, ev: event.Event) -> None:
        if self.done or not _ours(ev) or self.depth == 0:
            return
        self.depth -= 1
        if self.depth == 0 and self.timer is not None:
            self.timer.cancel()


def _ours(ev: event.Event) -> bool:
    dispatcher = (ev.data or {}).get("dispatcher")
    module = getattr(getattr(dispatcher, "py_func", None), "__module__", "") or ""
    return module.startswith("tocabs.")


NOTICE = _Notice()
event.register("numba:compile", NOTICE)


def _symbol(func, args: tuple, restype: str) -> str:
    """The symbol by which kernels call the shared kernel ``func`` compiled for the argument types
    ``args`` with the return type ``restype``: the same in every process (numba's own names carry a
    per-process counter)."""
    digest = hashlib.sha1(f"{args} -> {restype}".encode()).hexdigest()[:20]
    return f"tocabs.shared.{func.__module__}.{func.__qualname__}.{digest}"


class StaleKernelCache(RuntimeError):
    """A kernel in numba's cache was compiled against a shared kernel that has changed since."""


class JitDisabled(RuntimeError):
    """numba's compiler is switched off (NUMBA_DISABLE_JIT): the records cannot reach the kernels."""


class _Ready:
    """Run before a kernel calling a shared kernel is loaded from the cache (numba's reload_init):
    compiles, or loads, the shared kernel for the argument types, which defines its symbol, and raises
    :class:`StaleKernelCache` if its return type is no longer the one the caller was compiled against
    (numba keys a kernel's cache on its own source file only: the shared kernel's may have changed
    while the caller's did not). Picklable."""

    def __init__(self, module: str, qualname: str, args: tuple, restype: str | None = None) -> None:
        # restype None: pickled by a tocabs whose symbols did not name the return type (stale as well)
        self.module, self.qualname, self.args, self.restype = module, qualname, args, restype

    def __call__(self) -> None:
        dispatcher = getattr(importlib.import_module(self.module), self.qualname)
        dispatcher.compile(self.args)
        now = str(dispatcher.overloads[tuple(self.args)].signature.return_type)
        if now != self.restype:
            cache = numba.config.CACHE_DIR or "the __pycache__ folders beside tocabs' sources"
            raise StaleKernelCache(
                f"numba's cache ({cache}) holds a kernel compiled against an older {self.module}.{self.qualname} "
                f"(returning {self.restype}; it now returns {now}): delete the cache and run again"
            )

    def __reduce__(self):
        return _Ready, (self.module, self.qualname, self.args, self.restype)

    def _key(self) -> tuple:
        return self.module, self.qualname, self.args, self.restype

    def __eq__(self, other) -> bool:
        return isinstance(other, _Ready) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


def _call_by_symbol(name: str, fndesc, ready: _Ready):
    """The lowering of a call to a shared kernel: a call of the external function ``name`` (numba's calling
    convention, as numba calls a kernel it links), whose loading from the cache first runs ``ready``."""

    def imp(context, builder, sig, args):
        fnty = context.call_conv.get_function_type(fndesc.restype, fndesc.argtypes)
        fn = cgutils.get_or_insert_function(builder.module, fnty, name)
        context.call_conv.decorate_function(fn, fndesc.args, fndesc.argtypes, noalias=fndesc.noalias)
        context.active_code_library._reload_init.add(ready)
        status, retval = context.call_conv.call_function(builder, fn, fndesc.restype, fndesc.argtypes, args)
        with cgutils.if_unlikely(builder, status.is_error):
            context.call_conv.return_status_propagate(builder, status)
        retval = imputils.fix_returning_optional(context, builder, sig, status, retval)
        return imputils.impl_ret_new_ref(context, builder, fndesc.restype, retval)

    imp.signature = fndesc.argtypes
    imp.libs = ()
    return imp


class _Shared:
    """Dispatcher mixin of a shared kernel: each compiled signature is published under its
    :func:`_symbol`, and kernels calling it call that symbol instead of linking its code."""

    shared = False

    def add_overload(self, cres):
        super().add_overload(cres)
        if not self.shared or cres.objectmode:
            return
        args, restype = tuple(cres.signature.args), str(cres.signature.return_type)
        name = _symbol(self.py_func, args, restype)
        ll.add_symbol(name, cres.library.get_pointer_to_function(cres.fndesc.llvm_func_name))
        ready = _Ready(self.py_func.__module__, self.py_func.__qualname__, args, restype)
        impl = _call_by_symbol(name, cres.fndesc, ready)
        selector = OverloadSelector()
        selector.append(impl, impl.signature)
        self.targetctx._defns[cres.entry_point] = selector  # replaces numba's call, which links the library


class _InnerDispatcher(_Shared, CPUDispatcher):
    """A kernel compiled without a Python entry: only compiled kernels call it."""

    def __call__(self, *args, **kwargs):
        raise TypeError(f"{self.py_func.__qualname__} is called only from compiled kernels (it has no Python entry)")


def inner(func=None, inline: str = "never", shared: bool = False, fastmath: set[str] | frozenset[str] = frozenset()):
    """``func`` as an inner kernel: like ``njit(cache=True)``, without a Python entry (module docstring);
    shared: compiled once and called by symbol from the kernels calling it (module docstring); fastmath:
    numba's fast-math flags for its code and the kernels inlined into it."""
    if func is None:
        return lambda f: inner(f, inline, shared, fastmath)
    options = {"nopython": True, "no_cpython_wrapper": True, "no_cfunc_wrapper": True, "inline": inline}
    if fastmath:
        options["fastmath"] = set(fastmath)
    dispatcher = _InnerDispatcher(func, targetoptions=options)
    dispatcher.shared = shared
    dispatcher.enable_caching()
    return dispatcher


def inlined(func):
    """``func`` as an inner kernel that numba inlines into each kernel calling it (module docstring)."""
    return inner(func, inline="always")


@structref.register
class Record(types.StructRef):
    """A record as kernels take it: a reference to a struct of the record's fields (module docstring)."""


class RecordProxy(structref.StructRefProxy):
    """The Python handle of a :class:`Record` (Python code reads the namedtuple it was built from)."""


structref.define_boxing(Record, RecordProxy)

_READONLY: dict[type, bool] = {}  # the registered namedtuple classes: whether their arrays are read-only
_TWINS: dict[int, tuple[tuple, RecordProxy]] = {}  # id(record) -> (record, its compiled twin), newest last
TWINS_KEPT = 32  # twins kept for records Python passes again
_TWINS_LOCK = threading.Lock()


def record(cls: type, *, readonly: bool = False) -> type:
    """Register the namedtuple class ``cls`` as a record that kernels take by reference (:func:`compiled`);
    readonly: its arrays are typed read-only in the kernels (the model, which no kernel writes)."""
    _READONLY[cls] = readonly
    return cls


_FIELD_TYPES: dict[tuple, types.Type] = {}  # an array's (type fingerprint, aligned, readonly) -> its field type
_RECORD_TYPES: dict[tuple, Record] = {}  # the fields' (name, type) pairs -> their Record type


def _field_type(value, readonly: bool) -> types.Type:
    """numba's type of a record's field (arrays read-only where ``readonly``). An array's is memoised by
    numba's type fingerprint (dtype, dimensions, layout, writeable: numba's own dispatch key) and its
    alignment, a few us against numba.typeof's tens to hundreds; other values are typed each time."""
    key = None
    if isinstance(value, np.ndarray):
        try:
            key = (_dispatcher.compute_fingerprint(value), value.flags.aligned, readonly)
        except NotImplementedError:  # dtypes numba's dispatch does not fingerprint
            pass
    ty = _FIELD_TYPES.get(key) if key is not None else None
    if ty is None:
        ty = numba.typeof(value)
        if readonly and isinstance(ty, types.Array):
            ty = ty.copy(readonly=True)
        if key is not None:
            _FIELD_TYPES[key] = ty
    return ty


def _record_type(rec: tuple) -> Record:
    """The Record type of the registered record ``rec`` (one per layout of field types)."""
    readonly = _READONLY[type(rec)]
    fields = tuple((name, _field_type(v, readonly)) for name, v in zip(rec._fields, rec, strict=True))
    ty = _RECORD_TYPES.get(fields)
    if ty is None:
        ty = _RECORD_TYPES.setdefault(fields, Record(list(fields)))
    return ty


@intrinsic
def _from_tuple(typingctx, struct_type, values):
    """A new Record of type ``struct_type`` holding the values of the tuple ``values``, field by field
    (references to the same arrays; like structref.new followed by one setattr per field)."""
    from numba.experimental.jitclass.base import imp_dtor

    inst_type = struct_type.instance_type

    def codegen(context, builder, signature, args):
        model = context.data_model_manager[inst_type.get_data_type()]
        alloc_type = model.get_value_type()
        meminfo = context.nrt.meminfo_alloc_dtor(
            builder,
            context.get_constant(types.uintp, context.get_abi_sizeof(alloc_type)),
            imp_dtor(context, builder.module, inst_type),
        )
        data_pointer = builder.bitcast(context.nrt.meminfo_data(builder, meminfo), alloc_type.as_pointer())
        builder.store(cgutils.get_null_value(alloc_type), data_pointer)
        inst = context.make_helper(builder, inst_type)
        inst.meminfo = meminfo
        data = structref._Utils(context, builder, inst_type).get_data_struct(inst._getvalue())
        for k, (name, field_type) in enumerate(inst_type.field_dict.items()):
            value = context.cast(builder, builder.extract_value(args[1], k), values.types[k], field_type)
            context.nrt.incref(builder, field_type, value)
            setattr(data, name, value)
        return inst._getvalue()

    return inst_type(struct_type, values), codegen


@numba.njit(cache=True)
def _build(struct_type, values):
    return _from_tuple(struct_type, values)


def compiled(rec: tuple) -> RecordProxy:
    """The compiled twin of the registered record ``rec``: a Record referencing the same arrays (built
    once per record: the last TWINS_KEPT are kept, with their records, so an id is never reused)."""
    hit = _TWINS.get(id(rec))
    if hit is not None and hit[0] is rec:
        return hit[1]
    if numba.config.DISABLE_JIT:
        raise JitDisabled("NUMBA_DISABLE_JIT is set: tocabs' kernels need numba's compiler (their records are "
                          "compiled structures); unset it to run")  # fmt: skip
    twin = _build(_record_type(rec), tuple(rec))  # a plain tuple: no record class in _build's cache index
    with _TWINS_LOCK:  # runs in threads build twins at once
        _TWINS[id(rec)] = rec, twin
        while len(_TWINS) > TWINS_KEPT:
            del _TWINS[next(iter(_TWINS))]
    return twin


class _EntryDispatcher(_Shared, CPUDispatcher):
    """A kernel that Python calls: registered records among the arguments travel as their twins."""

    def __call__(self, *args, **kwargs):
        args = [compiled(a) if type(a) in _READONLY else a for a in args]
        kwargs = {k: compiled(a) if type(a) in _READONLY else a for k, a in kwargs.items()}
        return super().__call__(*args, **kwargs)


def entry(func=None, shared: bool = False, **options):
    """``njit(cache=True, **options)`` for a kernel that Python calls with the namedtuple records,
    which reach the kernel as their compiled twins (:func:`compiled`); shared: as for :func:`inner`."""
    if func is None:
        return lambda f: entry(f, shared, **options)
    dispatcher = _EntryDispatcher(func, targetoptions={"nopython": True, **options})
    dispatcher.shared = shared
    dispatcher.enable_caching()
    return dispatcher


FEATURES = ("contact", "waves", "slack", "added_mass", "jumps", "floating")  # optional mechanisms (module docstring)


class Features(frozenset):
    """The names (of :data:`FEATURES`) of the optional mechanisms a model uses; in kernels its type names them."""

    def __new__(cls, names=()):
        names = frozenset(names)
        if not names <= set(FEATURES):
            raise ValueError(f"unknown features {sorted(names - set(FEATURES))}: expected some of {FEATURES}")
        return super().__new__(cls, names)


class FeaturesType(types.Type):
    """numba's type of a :class:`Features`: the feature names, in :data:`FEATURES` order (no data)."""

    def __init__(self, names: tuple[str, ...]) -> None:
        self.names = names
        super().__init__(name=f"Features({', '.join(names)})")


@typeof_impl.register(Features)
def _typeof_features(value: Features, c) -> FeaturesType:
    return FeaturesType(tuple(f for f in FEATURES if f in value))


register_model(FeaturesType)(models.OpaqueModel)


@unbox(FeaturesType)
def _unbox_features(typ, obj, c):
    return NativeValue(c.context.get_constant_null(typ))


def _has(feature: str, args: tuple, name: str) -> bool:
    """Whether the model among the argument types ``args`` (a Record with a ``features`` field) has ``feature``."""
    for a in args:
        if isinstance(a, Record) and "features" in a.field_dict:
            return feature in a.field_dict["features"].names
    raise errors.TypingError(f"{name}: no model (a record with a features field) among {args}")


def gated(feature: str, kernel, off=None):
    """What kernels call in place of the kernel ``kernel`` of the optional mechanism ``feature`` (module
    docstring): ``kernel`` where the model among the arguments has ``feature``, else a no-op returning
    ``off`` (None or a constant), or where ``off`` is a function ``off(*args)``, that function (compiled).
    Python cannot call it. ``kernel`` is not inlined by numba (:func:`inner`,
    not :func:`inlined`): numba cannot inline it through the gate's call with the arguments as a tuple."""
    if feature not in FEATURES:
        raise ValueError(f"unknown feature {feature!r}: expected one of {FEATURES}")
    if kernel.targetoptions.get("inline", "never") != "never":
        raise ValueError(f"{kernel.py_func.__qualname__}: a gated kernel must not be inlined (gated's docstring)")
    name = getattr(kernel, "__name__", "kernel")

    def stub(*args):
        raise TypeError(f"{name} (gated by the feature {feature!r}) is called only from compiled kernels")

    stub.__name__ = stub.__qualname__ = name
    stub.__module__ = kernel.py_func.__module__

    def on(*args):
        return kernel(*args)

    def constant(*args):
        return off

    no = off if callable(off) else constant

    @overload(stub)
    def _typing(*args):
        return on if _has(feature, args, name) else no

    return stub


@intrinsic
def borrowed(typingctx, array):
    """``array`` (any numba array) as a view of the same data holding no reference to its memory (module
    docstring): only for use during the call, while its owner (a record) keeps it alive."""
    if not isinstance(array, types.Array):
        return None

    def codegen(context, builder, signature, args):
        view = context.make_array(array)(context, builder, args[0])
        view.meminfo = cgutils.get_null_value(view.meminfo.type)  # no reference counted: NRT skips a null one
        view.parent = cgutils.get_null_value(view.parent.type)
        return view._getvalue()

    return array(array), codegen
