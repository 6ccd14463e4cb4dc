#pragma once
// Image files in and out, through OpenImageIO. Inputs: PNG (8/16-bit), JPEG, OpenEXR (scanline
// or tiled; a mip-mapped file is read at level 0; no subsampled channels) and Radiance .hdr.
// Outputs: PNG and OpenEXR, always
// written atomically (a temporary beside the target, then rename), so a failure never leaves
// a partial file.
//
// Values: read_image returns the file's numbers as stored, scaled to [0,1] for integer
// formats (8-bit /255, 16-bit /65535) and untouched for float formats. No colour decoding
// happens here; callers that hold sRGB data (diffuse maps) call srgb_to_linear().
// Channels: a gray file gives one channel "Y", a colour file "R","G","B"; alpha is dropped —
// except in EXR files written by write_exr, which record their channel order (attribute
// `inkmatChannelOrder`) and read back with exactly the channels and names they were written with.
#include <functional>
#include <cstdint>
#include <string>

#include <inkmat/core/image.h>

namespace inkmat {

/// The largest image a reader accepts, checked against the file's header before a pixel is
/// decoded (a small file may claim a huge image).
struct ImageSizeLimit {
  int max_side_px = 16384;                          // e.g. an 16384 x 8192 light probe
  std::int64_t max_pixels = std::int64_t{1} << 27;  // 16384 x 8192: 1.5 GiB as 3 floats
};

/// Reads an image; any problem (missing, unreadable, unknown format, corrupt or truncated
/// data, zero size, larger than `limit`) throws InputError naming `path` and what went wrong.
Image read_image(const std::string& path, const ImageSizeLimit& limit = {});

struct PngWriteOptions {
  int bit_depth = 8;         // 8 or 16
  bool encode_srgb = false;  // apply the sRGB transfer curve before quantising
};
/// Writes 1 or 3 channels (others: the first 3) clamped to [0,1].
void write_png(const Image& image, const std::string& path, const PngWriteOptions& options = {});

/// Writes every channel as 32-bit float under the image's channel names.
void write_exr(const Image& image, const std::string& path);

/// Runs write(temp_path) and renames the temporary onto `path`; on any exception the
/// temporary is removed and the exception passes on. The temporary keeps the extension of
/// `path` (encoders choose the format from it).
void write_atomically(const std::string& path, const std::function<void(const std::string& temp_path)>& write);
/// Writes `text` to `path` atomically (write_atomically); failure throws InputError naming it.
void write_text_atomically(const std::string& path, const std::string& text);

/// All of a command's outputs, or none. While one lives, every write_atomically in the process
/// keeps its finished temporary instead of renaming it; commit() renames them all onto their
/// targets once every write has succeeded. Destroyed without commit (an error, out of memory)
/// it removes the temporaries and the folders it created, so a failed command leaves nothing
/// new at any output path; SIGINT and SIGTERM remove them too (core/interrupt.h). One at a
/// time; writing one path twice in it is an error.
class OutputTransaction {
 public:
  OutputTransaction();
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  void commit();
};

/// The transaction in force, committed so far: every output written until now is put in place
/// (as commit() does) and the transaction goes on, so that a command of many jobs keeps each
/// finished job's files. discard_outputs() removes what was written since, as a failed job's.
void commit_outputs();
void discard_outputs();

/// A whole folder of outputs as one output of the transaction in force: returns a new, empty
/// folder beside `target` (".NAME.tmp-PID") to write everything into, where files are renamed
/// into place at once so that the command can read back what it wrote. commit() then moves
/// every file into `target` (created if missing; files of the same name are replaced, others
/// kept); without commit, or on SIGINT/SIGTERM, the staged folder is removed with its
/// contents. `target` being a file is an InputError naming `option`. Needs an
/// OutputTransaction.
std::string stage_output_folder(const std::string& target, const std::string& option);

/// A new private folder under the system's temporary folder for a command's intermediate files
/// ("inkmat-NAME-PID"): writes in it are immediate, and it is removed with its contents when the
/// transaction ends, committed or not, or on SIGINT/SIGTERM. Needs an OutputTransaction.
std::string scratch_folder(const std::string& name);

/// Creates `folder` and its parents if missing; inside an OutputTransaction the folders it
/// created are removed again unless the transaction commits.
void create_output_folder(const std::string& folder);

double srgb_to_linear(double encoded);
double linear_to_srgb(double linear);
/// Applies srgb_to_linear to channels 0..2 in place.
void decode_srgb(Image& image);

}  // namespace inkmat
