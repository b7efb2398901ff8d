"""Views of arrays without reference counting, for the compiled kernels' hot loops.

numba counts the references to an array atomically: each array, or tuple holding one, that is
handed to an inlined function or bound to a new name costs an atomic increment and decrement
(more when two threads share the array, as the blocks of a batch share the profile tables). In
the contact kernels that was about a fifth of the time (docs/performance.md; benchmarks/bench_nn.py).
:func:`borrowed` gives a view of a C-contiguous array's memory
that carries no reference count (writable, aligned ones), and of each such array in a tuple (a profile table's (packed
array, kind), a kernel's arguments at once, or a kernel record -- a NamedTuple, nested records included: its fields
then read as borrowed views); anything else is returned as it is.

The rule that makes this safe: a kernel borrows only its own arguments, whose owner (the caller)
keeps them alive for the whole call, and never returns or stores a borrowed view (it does not
keep its memory alive). Arrays a kernel allocates itself are not borrowed: numba frees them
after their last use.
"""

from __future__ import annotations

from numba import types
from numba.core import cgutils
from numba.core.imputils import impl_ret_new_ref
from numba.extending import lower_builtin, type_callable


def borrowed(value):
    """``value`` with its C-contiguous arrays (it, or those in a tuple or record, at any depth) as
    views without reference counting, in compiled code (see the module docstring for when it is
    safe); in Python the value itself."""
    return value


def _is_borrowable(ty):
    return isinstance(ty, types.Array) and ty.layout == "C" and ty.mutable and ty.aligned


@type_callable(borrowed)
def _borrowed_type(context):
    def typer(value):
        return value
    return typer


@lower_builtin(borrowed, types.Any)
def _borrowed_lowering(context, builder, signature, args):
    """The same struct with its arrays' meminfo (and parent) null, so that numba's reference
    counting of them does nothing (numba.carray's views are made alike). Typed and lowered here
    directly, with no function to compile per argument type (an inline overload compiled one for
    each of a run's dozen argument types, 0.2 CPU s each)."""
    def one(ty, val):
        if _is_borrowable(ty):
            ary = context.make_array(ty)(context, builder, value=val)
            ary.meminfo = context.get_constant_null(types.MemInfoPointer(ty.dtype))
            ary.parent = context.get_constant_null(types.pyobject)
            return ary._getvalue()
        if isinstance(ty, types.BaseTuple):
            out = cgutils.get_null_value(context.get_value_type(ty))
            for i, item in enumerate(ty):
                out = builder.insert_value(out, one(item, builder.extract_value(val, i)), i)
            return out
        context.nrt.incref(builder, ty, val)            # returned as a new reference
        return val
    return impl_ret_new_ref(context, builder, signature.return_type, one(signature.args[0], args[0]))
