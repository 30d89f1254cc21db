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

static double min3(double a, double b, double c) {
    double m = a < b ? a : b;
    return m < c ? m : c;
}

static double zhang_shasha(Py_ssize_t na, const double *la, const int *lmla, Py_ssize_t nka, const int *kra,
                           Py_ssize_t nb, const double *lb, const int *lmlb, Py_ssize_t nkb, const int *krb,
                           double *td, double *fd) {
    for (Py_ssize_t ki = 0; ki < nka; ki++) {
        for (Py_ssize_t kj = 0; kj < nkb; kj++) {
            int i = kra[ki], j = krb[kj];
            int ioff = lmla[i] - 1, joff = lmlb[j] - 1;
            int m = i - ioff + 1, n = j - joff + 1;
            fd[0] = 0.0;
            for (int x = 1; x < m; x++) fd[x * n] = fd[(x - 1) * n] + la[x + ioff];
            for (int y = 1; y < n; y++) fd[y] = fd[y - 1] + lb[y + joff];
            for (int x = 1; x < m; x++) {
                int xi = x + ioff;
                for (int y = 1; y < n; y++) {
                    int yj = y + joff;
                    double del = fd[(x - 1) * n + y] + la[xi];
                    double ins = fd[x * n + y - 1] + lb[yj];
                    if (lmla[xi] == lmla[i] && lmlb[yj] == lmlb[j]) {
                        double value = min3(del, ins, fd[(x - 1) * n + y - 1] + fabs(la[xi] - lb[yj]));
                        fd[x * n + y] = value;
                        td[(Py_ssize_t)xi * nb + yj] = value;
                    } else {
                        int p = lmla[xi] - 1 - ioff, q = lmlb[yj] - 1 - joff;
                        fd[x * n + y] = min3(del, ins, fd[p * n + q] + td[(Py_ssize_t)xi * nb + yj]);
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
 * itself. Stops as soon as the distance cannot stay below ``limit``: every alignment
 * passes row x at some column y and the rest costs at least the difference of the
 * remaining lengths, so min over y of row[y] + |rest_a - rest_b[y]| is a lower bound;
 * returns it when it reaches ``limit``. row: (nb + 1) doubles, rest_b: 3 (nb + 1). */
static double euler_distance(Py_ssize_t na, const double *a, Py_ssize_t nb, const double *b, double limit,
                             double *row, double *rest_b) {
    /* row holds row[y] - prefix_b[y] (prefix_b: the lengths of b[0..y)), so that the
     * insertions of a row are a running minimum; rest_b[y] = the lengths of b[y..) */
    double rest_a = 0.0;
    for (Py_ssize_t x = 0; x < na; x++) rest_a += fabs(a[x]);
    double *prefix = rest_b + nb + 1, *cost_b = prefix + nb + 1;
    prefix[0] = 0.0;
    for (Py_ssize_t y = 1; y <= nb; y++) {
        cost_b[y] = fabs(b[y - 1]);
        prefix[y] = prefix[y - 1] + cost_b[y];
    }
    for (Py_ssize_t y = 0; y <= nb; y++) {
        rest_b[y] = prefix[nb] - prefix[y];
        row[y] = 0.0;
    }
    for (Py_ssize_t x = 1; x <= na; x++) {
        double ax = a[x - 1], cost_a = fabs(ax);
        rest_a -= cost_a;
        /* deletions and substitutions from the row above (no dependence along the row),
         * from the last column down so that row[y - 1] is still the row above */
        for (Py_ssize_t y = nb; y >= 1; y--) {
            double deleted = row[y] + cost_a;
            double substituted = row[y - 1] - cost_b[y] + fabs(ax - b[y - 1]);
            row[y] = deleted < substituted ? deleted : substituted;
        }
        row[0] += cost_a;
        /* insertions: a running minimum, and the bound */
        double running = row[0], bound = row[0] + fabs(rest_a - rest_b[0]);
        for (Py_ssize_t y = 1; y <= nb; y++) {
            running = row[y] < running ? row[y] : running;
            row[y] = running;
            double here = running + prefix[y] + fabs(rest_a - rest_b[y]);
            bound = here < bound ? here : bound;
        }
        if (bound >= limit) return bound;
    }
    return row[nb] + prefix[nb];
}

/* search(query arrays..., library arrays..., order, bounds, best) -> (index, distance,
 * Euler-string distances, tree distances): the exact nearest neighbour among the library
 * trees visited in ``order`` (increasing lower ``bounds``), stopping when a bound reaches
 * the best distance; candidates whose Euler-string bound reaches it are skipped without
 * the tree distance. */
static PyObject *py_search(PyObject *self, PyObject *args) {
    Py_buffer q[4], lib[6], ord, bnd;
    double best;
    int use_strings;
    if (!PyArg_ParseTuple(args, "y*y*y*y*y*y*y*y*y*y*y*y*dp", &q[0], &q[1], &q[2], &q[3], &lib[0], &lib[1], &lib[2],
                          &lib[3], &lib[4], &lib[5], &ord, &bnd, &best, &use_strings))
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
    if (!td || !fd || !row || !prefix) {
        PyErr_NoMemory();
        goto done;
    }
    long best_index = -1, strings = 0, trees = 0;
    const double *post = lib[0].buf, *euler = lib[3].buf;
    const int *lml = lib[1].buf, *kr = lib[2].buf;
    for (Py_ssize_t k = 0; k < count; k++) {
        int t = order[k];
        if (t < 0 || t >= ntrees) {
            PyErr_SetString(PyExc_IndexError, "search: order names a tree that is not in the library");
            goto done;
        }
        if (bounds[t] >= best) break;
        Py_ssize_t off = node_off[t], n = node_off[t + 1] - off;
        if (use_strings) {
            strings++;
            if (0.5 * euler_distance(2 * nq, q[3].buf, 2 * n, euler + 2 * off, 2.0 * best, row, prefix) >= best)
                continue;
        }
        trees++;
        double d = zhang_shasha(nq, q[0].buf, q[1].buf, nkq, q[2].buf, n, post + off, lml + off,
                                kr_off[t + 1] - kr_off[t], kr + kr_off[t], td, fd);
        if (d < best) {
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
    if (!td || !fd) {
        free(td);
        free(fd);
        PyErr_NoMemory();
        goto done;
    }
    double d = zhang_shasha(na, b[0].buf, b[1].buf, nka, b[2].buf, nb, b[3].buf, b[4].buf, nkb, b[5].buf, td, fd);
    free(td);
    free(fd);
    result = PyFloat_FromDouble(d);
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

static PyMethodDef methods[] = {
    {"zhang_shasha", py_zhang_shasha, METH_VARARGS,
     "zhang_shasha(lengths_a, leftmost_a, keyroots_a, lengths_b, leftmost_b, keyroots_b) -> float\n"
     "Postorder float64 lengths and int32 leftmost leaves and keyroots of two trees."},
    {"search", py_search, METH_VARARGS,
     "search(query post lengths, leftmost, keyroots, pre lengths, library post lengths, leftmost, keyroots,\n"
     "Euler strings, node offsets, keyroot offsets, order, bounds, best, use_strings) -> (index, distance, strings, trees)"},
    {"euler_distance", py_euler_distance, METH_VARARGS,
     "euler_distance(signed Euler string a, b, limit) -> float: their edit distance, or a lower bound of it\n"
     "that reaches limit (twice a lower bound of the trees' edit distance)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_ted", "Tree edit distance in C.", -1, methods};

PyMODINIT_FUNC PyInit__ted(void) { return PyModule_Create(&module); }
