#pragma once
// Where inkmat's helper files are: the image codec module (core/image_codec.h) and the model
// reader program (scene/mesh.h). An installation puts them in PREFIX/libexec/inkmat/; a build
// puts them beside its programs (and its Python module).
#include <filesystem>
#include <vector>

namespace inkmat {

/// The folders to look in, in order: the one set_helper_folder gave, then, relative to the file this code was linked into (the
/// program for the CLI and a static link, libinkmat.so, the Python module): that file's
/// folder and its ../libexec/inkmat (the CLI in PREFIX/bin, libinkmat.so in PREFIX/lib); then
/// the installation's own PREFIX/libexec/inkmat (a program of anyone's linking
/// the static library). Callers add the build tree's folder last.
std::vector<std::filesystem::path> helper_folders();

/// A folder helper_folders() tries first (the public API's set_helper_folder).
void set_helper_folder(const std::filesystem::path& folder);

}  // namespace inkmat
