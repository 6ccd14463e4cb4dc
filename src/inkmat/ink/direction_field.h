#pragma once
// The direction field of flow hatching (issue 11; the stroke direction that paper §5.3 leaves
// to "vertical or horizontal"): per point of the view, the direction tone lines run in.
//
//   input:  the view's mask, camera-space normals (x right, y up, z towards the camera), the
//           tone the marks reproduce, uv and the material texture's size in texture pixels
//           (for the material's dominant orientation, §4.3), DirectionFieldOptions
//   output: DirectionField — an axial unit direction (x right, y down; a line and its reverse
//           are the same) at any point of the view, smooth, defined everywhere on the object
//
// Two sources, by precedence:
//  * material: where the abstraction has a dominant orientation theta (texture-space stroke
//    direction, texture.h's angle convention), the lines run along it as laid on the surface:
//    the screen direction is J^-1 (cos theta, -sin theta), J the Jacobian of the texture pixel
//    position (u W, (1 − v) H) over the view's pixels, so oak's hatching follows the grain
//    round the sphere;
//  * form: otherwise the lines run where the shape and the shading change least — the minor
//    axis of the structure tensor of the normals' screen gradient (parallel to silhouettes:
//    rings round a sphere, along a tube; the projected principal direction of least normal
//    change) plus that of the tone's gradient (along iso-tones), each normalised to its
//    coherence so that neither the silhouette's steep normals nor noise dominate.
// The tensors are summed as double-angle vectors (2 theta), which makes directions and their
// reverses agree, and smoothed with a Gaussian of smoothing_px over the object (normalised
// convolution): on flat, noisy or faceted regions (a low-poly mesh's facets give gradients only
// at their edges) the field is the average of its surroundings and does not flip or swirl.
// Where every source vanishes (a flat, evenly lit plane) the field is default_angle_rad.
//
// The field is computed on a grid of about 256 px on the larger side (area averaging of the
// inputs) and read bilinearly in the double-angle form; the smoothing is far coarser than the
// grid, so nothing is lost.
#include <optional>
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/core/vec.h>

namespace inkmat {

struct DirectionFieldOptions {
  double smoothing_fraction = 0.03;  // sigma of the form field's smoothing / the view's larger side
  double material_smoothing_fraction = 0.008;  // sigma for the material field (keeps the grain's turns)
  double cross_smoothing_fraction = 0.08;      // sigma of the crossing families' field
  double tone_weight = 3;            // the tone tensor's weight against the form's
  double normal_smoothing_fraction = 0.03;  // sigma of the normals' smoothing (facets) / the larger side
  double default_angle_rad = 0.7853981633974483;  // 45 degrees (displayed, counter-clockwise)
};

struct DirectionFieldInputs {
  const Image* mask = nullptr;     // required
  const Image* normals = nullptr;  // may be null or empty (flat)
  const Image* tone = nullptr;     // may be null or empty
  const Image* uv = nullptr;       // needed for the material orientation
  double texture_width_px = 0, texture_height_px = 0;  // one uv unit in texture pixels (with uv_scale)
  std::optional<double> orientation_rad;  // the material's first dominant orientation
};

class DirectionField {
 public:
  DirectionField() = default;
  /// The unit direction at p (drawing px), rotated by `angle_rad` counter-clockwise as
  /// displayed; the sign is the one closer to `prefer` (pass {0, 0} for any).
  Vec2 at(const Vec2& p, double angle_rad = 0, const Vec2& prefer = {0, 0}) const;
  /// The same, read from the field smoothed further (cross_smoothing_fraction): the direction
  /// the crossing families turn from, so that their lines run straighter across the form
  /// (lines at an angle to curved ones converge, and every convergence ends a line).
  Vec2 at_coarse(const Vec2& p, double angle_rad = 0, const Vec2& prefer = {0, 0}) const;
  /// The field as a width x height 2-channel image (X, Y), 0 off the mask.
  Image to_image(const Image& mask) const;
  bool empty() const { return grid_w_ == 0; }
  bool from_material() const { return from_material_; }

 private:
  friend DirectionField compute_direction_field(const DirectionFieldInputs& in, const DirectionFieldOptions& o);
  int width_ = 0, height_ = 0;   // the view
  int grid_w_ = 0, grid_h_ = 0;  // the grid
  double cell_ = 1;              // view px per grid cell
  std::vector<float> c2_, s2_;   // unit double-angle vector per grid cell
  std::vector<float> c2_coarse_, s2_coarse_;
  Vec2 read(const std::vector<float>& c2, const std::vector<float>& s2, const Vec2& p, double angle_rad,
            const Vec2& prefer) const;
  bool from_material_ = false;
};

DirectionField compute_direction_field(const DirectionFieldInputs& in, const DirectionFieldOptions& options = {});

}  // namespace inkmat
