// The importable extension module: `import falcor` from any Python 3 with bin/ on PYTHONPATH,
// so render graphs can be driven as a library, not only by scripts inside the runner.
#include "Mogwai/FalcorBindings.h"

PYBIND11_MODULE(falcor, module) { viscache::bindFalcor(module); }
