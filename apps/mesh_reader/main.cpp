// inkmat_mesh_reader MODEL: reads a model file (scene/mesh.h: load_mesh_in_process) and writes
// the mesh, or the error, to standard output for load_mesh, which runs this program so that a
// crash or a hang of Assimp's reader ends here and not in the caller. Not for users.
#include <unistd.h>

#include <cstdio>
#include <string>

#include <inkmat/scene/mesh.h>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: inkmat_mesh_reader MODEL (run by inkmat to read a model file)\n");
    return 2;
  }
  // _exit: the reply is written; nothing is left to flush, and a sanitized build's leak check
  // at exit would report what Assimp keeps after a broken file and turn the exit code non-zero.
  _exit(inkmat::serve_mesh_reply(1, argv[1]));
}
