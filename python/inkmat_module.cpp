// placeholder: the Python module is being written
#include <pybind11/pybind11.h>
PYBIND11_MODULE(_inkmat, m) { m.doc() = "inkmat"; }
