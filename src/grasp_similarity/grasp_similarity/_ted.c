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

/* String edit distance of two label sequences with the same costs: a lower bound of the
 * tree edit distance when the sequences are the trees' preorder (or postorder)
 * traversals, as a tree edit mapping keeps both orders. row: (nb + 1) doubles. */
static double string_distance(Py_ssize_t na, const double *a, Py_ssize_t nb, const double *b, double *row) {
    row[0] = 0.0;
    for (Py_ssize_t y = 1; y <= nb; y++) row[y] = row[y - 1] + b[y - 1];
    for (Py_ssize_t x = 1; x <= na; x++) {
        double diagonal = row[0];
        row[0] += a[x - 1];
        for (Py_ssize_t y = 1; y <= nb; y++) {
            double up = row[y];
            row[y] = min3(up + a[x - 1], row[y - 1] + b[y - 1], diagonal + fabs(a[x - 1] - b[y - 1]));
            diagonal = up;
        }
    }
    return row[nb];
}

/* search(query arrays..., library arrays..., order, bounds, best) -> (index, distance,
 * string distances, tree distances): the exact nearest neighbour among the library trees
 * visited in ``order`` (increasing lower ``bounds``), stopping when a bound reaches the
 * best distance; candidates whose preorder or postorder string distance reaches it are
 * skipped without the tree distance. */
static PyObject *py_search(PyObject *self, PyObject *args) {
    Py_buffer q[4], lib[6], ord, bnd;
    double best;
    int use_strings;
    if (!PyArg_ParseTuple(args, "y*y*y*y*y*y*y*y*y*y*y*y*dp", &q[0], &q[1], &q[2], &q[3], &lib[0], &lib[1], &lib[2],
                          &lib[3], &lib[4], &lib[5], &ord, &bnd, &best, &use_strings))
        return NULL;
    PyObject *result = NULL;
    /* query: post lengths, post leftmost, keyroots, pre lengths
     * library: post lengths, post leftmost (local indices), keyroots, pre lengths (concatenated),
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
    double *row = calloc((size_t)(max_nodes + 1), sizeof(double));
    if (!td || !fd || !row) {
        PyErr_NoMemory();
        goto done;
    }
    long best_index = -1, strings = 0, trees = 0;
    const double *post = lib[0].buf, *pre = lib[3].buf;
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
            if (string_distance(nq, q[3].buf, n, pre + off, row) >= best) continue;
            if (string_distance(nq, q[0].buf, n, post + off, row) >= best) continue;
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

static PyMethodDef methods[] = {
    {"zhang_shasha", py_zhang_shasha, METH_VARARGS,
     "zhang_shasha(lengths_a, leftmost_a, keyroots_a, lengths_b, leftmost_b, keyroots_b) -> float\n"
     "Postorder float64 lengths and int32 leftmost leaves and keyroots of two trees."},
    {"search", py_search, METH_VARARGS,
     "search(query post lengths, leftmost, keyroots, pre lengths, library post lengths, leftmost, keyroots,\n"
     "pre lengths, node offsets, keyroot offsets, order, bounds, best, use_strings) -> (index, distance, strings, trees)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_ted", "Tree edit distance in C.", -1, methods};

PyMODINIT_FUNC PyInit__ted(void) { return PyModule_Create(&module); }
