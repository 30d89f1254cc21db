/* Zhang-Shasha ordered-tree edit distance with numeric labels (branch lengths):
 * deleting or inserting a node costs its length, relabelling the difference of the
 * lengths. The trees come as postorder arrays prepared in tree_distance.py (lengths,
 * leftmost leaf of each node, keyroots). The same algorithm as the pure-Python
 * tree_distance._zhang_shasha_py, which the tests compare it against; written in C
 * because a Python pair of 40-node trees takes milliseconds and the permissive tree
 * edit distance packages on PyPI (zss, apted) are pure Python as well. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>

/* The forest distances of a keyroot pair are kept shifted by the column's prefix of
 * b's lengths (F[x][y] = fd[x][y] - prefix[y]): an insertion then costs nothing more in
 * F, so the one dependence along a row is a running minimum, not an addition and a
 * minimum; the column data of a keyroot of b (prefix, where its leftmost forest starts,
 * the prefix difference to there) are computed once for all keyroots of a.
 * work: 2 (nb + 1) doubles and (nb + 1) ints. */
static double zhang_shasha(Py_ssize_t na, const double *la, const int *lmla, Py_ssize_t nka, const int *kra,
                           Py_ssize_t nb, const double *lb, const int *lmlb, Py_ssize_t nkb, const int *krb,
                           double *td, double *fd, double *work, int *qcol) {
    double *prefix = work, *gap = work + nb + 1;
    for (Py_ssize_t kj = 0; kj < nkb; kj++) {
        int j = krb[kj], joff = lmlb[j] - 1, n = j - joff + 1;
        prefix[0] = 0.0;
        for (int y = 1; y < n; y++) {
            prefix[y] = prefix[y - 1] + lb[y + joff];
            qcol[y] = lmlb[y + joff] - 1 - joff;
            gap[y] = prefix[qcol[y]] - prefix[y];
        }
        for (Py_ssize_t ki = 0; ki < nka; ki++) {
            int i = kra[ki], ioff = lmla[i] - 1, m = i - ioff + 1;
            for (int y = 0; y < n; y++) fd[y] = 0.0;
            for (int x = 1; x < m; x++) {
                int xi = x + ioff, p = lmla[xi] - 1 - ioff;
                double a = la[xi], *row = fd + (Py_ssize_t)x * n;
                const double *above = row - n, *from = fd + (Py_ssize_t)p * n;
                double *tdrow = td + (Py_ssize_t)xi * nb + joff;
                double running = above[0] + a;          /* column 0: everything deleted */
                row[0] = running;
                if (p == 0) {                           /* xi on i's leftmost path */
                    for (int y = 1; y < n; y++) {
                        double deleted = above[y] + a, other;
                        if (qcol[y] == 0) {
                            double c = lb[y + joff];
                            other = above[y - 1] - c + fabs(a - c);
                        } else {
                            other = gap[y] + tdrow[y];
                        }
                        double v = deleted < other ? deleted : other;
                        running = v < running ? v : running;
                        row[y] = running;
                        if (qcol[y] == 0) tdrow[y] = running + prefix[y];
                    }
                } else {
                    for (int y = 1; y < n; y++) {
                        double deleted = above[y] + a, other = from[qcol[y]] + gap[y] + tdrow[y];
                        double v = deleted < other ? deleted : other;
                        running = v < running ? v : running;
                        row[y] = running;
                    }
                }
            }
        }
    }
    return td[(na - 1) * nb + nb - 1];
}

/* Edit distance of two signed Euler strings (each node of a tree gives +length on
 * entering and -length, -0.0 for the root, on leaving it): an edit operation on a node
 * of length l changes the node's two symbols by l each, so half this string distance is
 * a lower bound of the tree edit distance (Akutsu's Euler-string bound, with lengths as
 * costs). A symbol is never substituted for one of the other kind for less than
 * deleting one and inserting the other, which |a - b| of the signed values gives by
 * itself.
 * Bounded by ``limit``: a result below it is the exact distance; otherwise it returns
 * ``limit`` (or |total_a - total_b| when that is larger), and the distance reaches it.
 * Two consequences of every path from (0, 0) to the end costing at least |done_a - done_b| + |rest_a - rest_b| where it passes a cell (the
 * symbol costs consumed and left on either side):
 * - a band: row x keeps only the columns where that reaches no further than ``limit``
 *   (a contiguous range that only moves right, since done_b grows along the row), the
 *   others are infinite;
 * - abandoning: once min over a row of the cell plus |rest_a - rest_b| reaches
 *   ``limit``, it stops.
 * row: (nb + 1) doubles, rest_b: 3 (nb + 1). */
static double euler_distance(Py_ssize_t na, const double *a, Py_ssize_t nb, const double *b, double limit,
                             double *row, double *rest_b) {
    /* row holds row[y] - prefix_b[y] (prefix_b: the costs of b[0..y)), so that the
     * insertions of a row are a running minimum; rest_b[y] = the costs of b[y..) */
    double total_a = 0.0;
    for (Py_ssize_t x = 0; x < na; x++) total_a += fabs(a[x]);
    double *prefix = rest_b + nb + 1, *cost_b = prefix + nb + 1;
    prefix[0] = 0.0;
    for (Py_ssize_t y = 1; y <= nb; y++) {
        cost_b[y] = fabs(b[y - 1]);
        prefix[y] = prefix[y - 1] + cost_b[y];
    }
    double total_b = prefix[nb], skew = total_a - total_b, slack = 0.5 * (limit - fabs(skew));
    if (slack < 0.0) return fabs(skew);
    /* a cell (x, y) with done_a = c is in the band when prefix[y] lies within
     * [min(c, c - skew) - slack, max(c, c - skew) + slack] */
    double low_shift = (skew > 0.0 ? -skew : 0.0) - slack, high_shift = (skew > 0.0 ? 0.0 : -skew) + slack;
    Py_ssize_t lo = 0, hi = 0;
    while (hi < nb && prefix[hi + 1] <= high_shift) hi++;
    for (Py_ssize_t y = 0; y <= nb; y++) {
        rest_b[y] = total_b - prefix[y];
        row[y] = y <= hi ? 0.0 : INFINITY;
    }
    double done_a = 0.0;
    for (Py_ssize_t x = 1; x <= na; x++) {
        double ax = a[x - 1], cost_a = fabs(ax);
        done_a += cost_a;
        double rest_a = total_a - done_a;
        Py_ssize_t new_lo = lo, new_hi = hi;
        while (new_lo <= nb && prefix[new_lo] < done_a + low_shift) new_lo++;
        while (new_hi < nb && prefix[new_hi + 1] <= done_a + high_shift) new_hi++;
        if (new_lo > new_hi) return limit;          /* no column left within the limit */
        /* one pass along the row: deletion from the cell above, substitution from the
         * one above-left (kept in ``diagonal`` before it is overwritten), insertion as a
         * running minimum; columns past the old band are still infinite from the start,
         * column new_lo - 1 is made infinite after the row */
        double running = INFINITY, bound = INFINITY, diagonal;
        Py_ssize_t y = new_lo;
        if (y == 0) {
            diagonal = row[0];
            row[0] += cost_a;
            running = row[0];
            bound = running + fabs(rest_a - rest_b[0]);
            y = 1;
        } else {
            diagonal = row[y - 1];
        }
        for (; y <= new_hi; y++) {
            double up = row[y];
            double deleted = up + cost_a, substituted = diagonal - cost_b[y] + fabs(ax - b[y - 1]);
            double v = deleted < substituted ? deleted : substituted;
            diagonal = up;
            running = v < running ? v : running;
            row[y] = running;
            double here = running + prefix[y] + fabs(rest_a - rest_b[y]);
            bound = here < bound ? here : bound;
        }
        if (new_lo > 0) row[new_lo - 1] = INFINITY;
        if (bound >= limit) return limit;
        lo = new_lo;
        hi = new_hi;
    }
    double distance = hi == nb ? row[nb] + prefix[nb] : INFINITY;
    return distance < limit ? distance : limit;
}

/* A binary min-heap of (Euler-string bound, tree) pairs: the candidates that passed the
 * Euler bound and wait for their exact distance. */
typedef struct {
    double key;
    int tree;
} Entry;

static void heap_push(Entry *heap, Py_ssize_t *size, double key, int tree) {
    Py_ssize_t k = (*size)++;
    while (k > 0 && heap[(k - 1) / 2].key > key) {
        heap[k] = heap[(k - 1) / 2];
        k = (k - 1) / 2;
    }
    heap[k].key = key;
    heap[k].tree = tree;
}

static Entry heap_pop(Entry *heap, Py_ssize_t *size) {
    Entry top = heap[0], last = heap[--(*size)];
    Py_ssize_t k = 0;
    for (;;) {
        Py_ssize_t c = 2 * k + 1;
        if (c >= *size) break;
        if (c + 1 < *size && heap[c + 1].key < heap[c].key) c++;
        if (heap[c].key >= last.key) break;
        heap[k] = heap[c];
        k = c;
    }
    if (*size > 0) heap[k] = last;
    return top;
}

/* search(query arrays..., library arrays..., order, bounds, best, use_strings, exact_every)
 * -> (index, distance, Euler-string distances, tree distances): the exact nearest
 * neighbour. A multi-step search (Seidl & Kriegel 1998) over two lower bounds: the
 * candidates come in ``order`` of increasing first ``bounds``; each gets its Euler-string
 * bound (abandoned once it reaches the best distance so far) and, if that is below the
 * best, waits in a heap. The exact distance is computed for the heap's smallest bound
 * when it is below the next first bound (nothing cheaper can come first), or after
 * ``exact_every`` Euler bounds without one, so that the best distance, and with it the
 * abandoning, tightens early. Stops when neither the next first bound nor the heap's
 * smallest is below the best distance: every candidate left has a lower bound at or
 * above it, so the answer is brute force's. Without strings: exact in ``order``. */
static PyObject *py_search(PyObject *self, PyObject *args) {
    Py_buffer q[4], lib[6], ord, bnd;
    double best;
    int use_strings, exact_every;
    if (!PyArg_ParseTuple(args, "y*y*y*y*y*y*y*y*y*y*y*y*dpi", &q[0], &q[1], &q[2], &q[3], &lib[0], &lib[1],
                          &lib[2], &lib[3], &lib[4], &lib[5], &ord, &bnd, &best, &use_strings, &exact_every))
        return NULL;
    PyObject *result = NULL;
    /* query: post lengths, post leftmost, keyroots, signed Euler string
     * library: post lengths, post leftmost (local indices), keyroots, Euler strings (concatenated),
     *          node offsets (n + 1 int32), keyroot offsets (n + 1 int32) */
    Py_ssize_t nq = q[0].len / (Py_ssize_t)sizeof(double), nkq = q[2].len / (Py_ssize_t)sizeof(int);
    Py_ssize_t count = ord.len / (Py_ssize_t)sizeof(int), ntrees = lib[4].len / (Py_ssize_t)sizeof(int) - 1;
    const int *order = ord.buf, *node_off = lib[4].buf, *kr_off = lib[5].buf;
    const double *bounds = bnd.buf;
    int max_nodes = 0;
    for (Py_ssize_t t = 0; t < ntrees; t++)
        if (node_off[t + 1] - node_off[t] > max_nodes) max_nodes = node_off[t + 1] - node_off[t];
    double *td = calloc((size_t)(nq * max_nodes) + 1, sizeof(double));
    double *fd = calloc((size_t)((nq + 1) * (max_nodes + 1)), sizeof(double));
    double *row = calloc((size_t)(2 * max_nodes + 1), sizeof(double));
    double *prefix = calloc((size_t)(3 * (2 * max_nodes + 1)), sizeof(double));
    Entry *heap = malloc((size_t)(count + 1) * sizeof(Entry));
    double *work = calloc((size_t)(2 * (max_nodes + 1)), sizeof(double));
    int *qcol = calloc((size_t)(max_nodes + 1), sizeof(int));
    if (!td || !fd || !row || !prefix || !heap || !work || !qcol) {
        PyErr_NoMemory();
        goto done;
    }
    for (Py_ssize_t k = 0; k < count; k++)
        if (order[k] < 0 || order[k] >= ntrees) {
            PyErr_SetString(PyExc_IndexError, "search: order names a tree that is not in the library");
            goto done;
        }
    if (exact_every < 1) exact_every = 1;
    long best_index = -1, strings = 0, trees = 0;
    const double *post = lib[0].buf, *euler = lib[3].buf;
    const int *lml = lib[1].buf, *kr = lib[2].buf;
    Py_ssize_t next = 0, waiting = 0;
    int since_exact = 0;
    for (;;) {
        double first = next < count ? bounds[order[next]] : INFINITY;
        int more = first < best;
        int ready = waiting > 0 && heap[0].key < best;
        if (!more && !ready) break;
        int t;
        if (ready && (!use_strings || !more || heap[0].key <= first || since_exact >= exact_every)) {
            t = heap_pop(heap, &waiting).tree;
            since_exact = 0;
        } else {
            t = order[next++];
            if (use_strings) {
                Py_ssize_t off = node_off[t], n = node_off[t + 1] - off;
                strings++;
                since_exact++;
                double e = 0.5 * euler_distance(2 * nq, q[3].buf, 2 * n, euler + 2 * off, 2.0 * best, row, prefix);
                double key = e > first ? e : first;
                if (key < best) heap_push(heap, &waiting, key, t);
                continue;
            }
        }
        Py_ssize_t off = node_off[t], n = node_off[t + 1] - off;
        trees++;
        double d = zhang_shasha(nq, q[0].buf, q[1].buf, nkq, q[2].buf, n, post + off, lml + off,
                                kr_off[t + 1] - kr_off[t], kr + kr_off[t], td, fd, work, qcol);
        if (d < best || (d == best && t < best_index)) {
            best = d;
            best_index = t;
        }
    }
    result = Py_BuildValue("ldll", best_index, best, strings, trees);
done:
    free(td);
    free(fd);
    free(row);
    free(prefix);
    free(heap);
    free(work);
    free(qcol);
    for (int k = 0; k < 4; k++) PyBuffer_Release(&q[k]);
    for (int k = 0; k < 6; k++) PyBuffer_Release(&lib[k]);
    PyBuffer_Release(&ord);
    PyBuffer_Release(&bnd);
    return result;
}

static PyObject *py_zhang_shasha(PyObject *self, PyObject *args) {
    Py_buffer b[6];
    if (!PyArg_ParseTuple(args, "y*y*y*y*y*y*", &b[0], &b[1], &b[2], &b[3], &b[4], &b[5])) return NULL;
    PyObject *result = NULL;
    Py_ssize_t na = b[0].len / (Py_ssize_t)sizeof(double), nb = b[3].len / (Py_ssize_t)sizeof(double);
    Py_ssize_t nka = b[2].len / (Py_ssize_t)sizeof(int), nkb = b[5].len / (Py_ssize_t)sizeof(int);
    if (na == 0 || nb == 0 || b[1].len != na * (Py_ssize_t)sizeof(int) || b[4].len != nb * (Py_ssize_t)sizeof(int)
        || nka == 0 || nkb == 0) {
        PyErr_SetString(PyExc_ValueError, "zhang_shasha: inconsistent tree arrays");
        goto done;
    }
    double *td = calloc((size_t)(na * nb), sizeof(double));
    double *fd = calloc((size_t)((na + 1) * (nb + 1)), sizeof(double));
    double *work = calloc((size_t)(2 * (nb + 1)), sizeof(double));
    int *qcol = calloc((size_t)(nb + 1), sizeof(int));
    if (td && fd && work && qcol) {
        double d = zhang_shasha(na, b[0].buf, b[1].buf, nka, b[2].buf, nb, b[3].buf, b[4].buf, nkb, b[5].buf, td, fd,
                                work, qcol);
        result = PyFloat_FromDouble(d);
    } else {
        PyErr_NoMemory();
    }
    free(td);
    free(fd);
    free(work);
    free(qcol);
done:
    for (int k = 0; k < 6; k++) PyBuffer_Release(&b[k]);
    return result;
}

static PyObject *py_euler_distance(PyObject *self, PyObject *args) {
    Py_buffer a, b;
    double limit;
    if (!PyArg_ParseTuple(args, "y*y*d", &a, &b, &limit)) return NULL;
    PyObject *result = NULL;
    Py_ssize_t na = a.len / (Py_ssize_t)sizeof(double), nb = b.len / (Py_ssize_t)sizeof(double);
    double *row = calloc((size_t)(nb + 1), sizeof(double)), *prefix = calloc((size_t)(3 * (nb + 1)), sizeof(double));
    if (!row || !prefix)
        PyErr_NoMemory();
    else
        result = PyFloat_FromDouble(euler_distance(na, a.buf, nb, b.buf, limit, row, prefix));
    free(row);
    free(prefix);
    PyBuffer_Release(&a);
    PyBuffer_Release(&b);
    return result;
}

/* sorted_bounds(library, query, out): out[k] = sum over the query's columns of
 * |library[k, i] - query[i]|, the sorted-lengths bound of every stored tree at once
 * (library: rows of zero-padded lengths sorted in decreasing order, at least as wide as
 * the query; out: one double per row). */
static PyObject *py_sorted_bounds(PyObject *self, PyObject *args) {
    Py_buffer lib, q, out;
    if (!PyArg_ParseTuple(args, "y*y*w*", &lib, &q, &out)) return NULL;
    PyObject *result = NULL;
    Py_ssize_t rows = out.len / (Py_ssize_t)sizeof(double), width = q.len / (Py_ssize_t)sizeof(double);
    if (rows == 0 || lib.len % (rows * (Py_ssize_t)sizeof(double)) != 0 ||
        lib.len / rows / (Py_ssize_t)sizeof(double) < width) {
        PyErr_SetString(PyExc_ValueError, "sorted_bounds: the library rows do not match the query or the output");
        goto done;
    }
    Py_ssize_t cols = lib.len / rows / (Py_ssize_t)sizeof(double);
    const double *m = lib.buf, *v = q.buf;
    double *o = out.buf;
    for (Py_ssize_t k = 0; k < rows; k++) {
        const double *r = m + k * cols;
        double sum = 0.0;
        for (Py_ssize_t i = 0; i < width; i++) sum += fabs(r[i] - v[i]);
        o[k] = sum;
    }
    result = Py_None;
    Py_INCREF(result);
done:
    PyBuffer_Release(&lib);
    PyBuffer_Release(&q);
    PyBuffer_Release(&out);
    return result;
}

static PyMethodDef methods[] = {
    {"zhang_shasha", py_zhang_shasha, METH_VARARGS,
     "zhang_shasha(lengths_a, leftmost_a, keyroots_a, lengths_b, leftmost_b, keyroots_b) -> float\n"
     "Postorder float64 lengths and int32 leftmost leaves and keyroots of two trees."},
    {"search", py_search, METH_VARARGS,
     "search(query post lengths, leftmost, keyroots, pre lengths, library post lengths, leftmost, keyroots,\n"
     "Euler strings, node offsets, keyroot offsets, order, bounds, best, use_strings, exact_every)\n"
     "-> (index, distance, strings, trees)"},
    {"sorted_bounds", py_sorted_bounds, METH_VARARGS,
     "sorted_bounds(library rows, query, out): out[k] = sum_i |library[k, i] - query[i]| over the query's width."},
    {"euler_distance", py_euler_distance, METH_VARARGS,
     "euler_distance(signed Euler string a, b, limit) -> float: their edit distance, or a lower bound of it\n"
     "that reaches limit (twice a lower bound of the trees' edit distance)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_ted", "Tree edit distance in C.", -1, methods};

PyMODINIT_FUNC PyInit__ted(void) { return PyModule_Create(&module); }
