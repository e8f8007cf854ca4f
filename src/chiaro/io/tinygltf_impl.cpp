// tinygltf's implementation, compiled once here with the same configuration as every file
// that includes <tiny_gltf.h>. Debian's libtinygltf.so was built with a configuration whose
// class layouts differ from what the header gives its users (its loader wrote past our
// TinyGLTF object: "free(): invalid size"), so chiaro does not link it. stb (Debian's
// libstb) decodes and encodes the images.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
