"""Numba kernels for topology walks (no validation here; see boundary.py and repair.py)."""

from .._numba import jit


@jit
def boundary_walk_kernel(ptr, dst, used, loop_vertices, loop_ends):
    """Chain directed boundary half-edges into loops.

    ``ptr`` (N + 1,) and ``dst`` (B,) are a CSR list of the boundary half-edges
    leaving each vertex; ``used`` (B,) must be False on entry. Loops start at
    their lowest-index vertex and follow the half-edge direction; their
    vertices go to ``loop_vertices`` (B,), and ``loop_ends[k]`` is one past the
    last vertex of loop ``k``. Returns the number of loops. A chain that
    cannot be closed (inconsistent winding) ends where it gets stuck.
    """
    n = ptr.shape[0] - 1
    n_loops = 0
    pos = 0
    for start in range(n):
        for h in range(ptr[start], ptr[start + 1]):
            if used[h]:
                continue
            used[h] = True
            loop_vertices[pos] = start
            pos += 1
            cur = dst[h]
            while cur != start:
                nxt = -1
                for g in range(ptr[cur], ptr[cur + 1]):
                    if not used[g]:
                        nxt = g
                        break
                if nxt < 0:
                    break
                used[nxt] = True
                loop_vertices[pos] = cur
                pos += 1
                cur = dst[nxt]
            loop_ends[n_loops] = pos
            n_loops += 1
    return n_loops


@jit
def propagate_flips_kernel(order, predecessors, relation, flip):
    """flip[v] = flip[pred[v]] XOR relation[v], visiting nodes in BFS ``order``.

    Roots (predecessor < 0) keep their value in ``flip`` (set on entry).
    """
    for i in range(order.shape[0]):
        v = order[i]
        p = predecessors[v]
        if p >= 0:
            flip[v] = flip[p] != relation[v]
