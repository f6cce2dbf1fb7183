// tinygltf's implementation, compiled into the fuzzer with its instrumentation. Images are
// never decoded by the importer (it installs its own image loader that skips them), so the
// build defines TINYGLTF_NO_STB_IMAGE(_WRITE) and the stb image reader and writer stay out.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
