#pragma once
// The one image type of inkmat (STYLE practice 7): planar float channels with names.
//
// Conventions, fixed here once:
//  * pixel (0,0) is the top-left corner; x grows to the right, y grows downwards;
//  * channel c of pixel (x,y) is data[(c*height + y)*width + x];
//  * values are linear (never sRGB-encoded) unless a function says otherwise;
//  * colour images name their channels "R","G","B"; single-channel images "Y".
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <inkmat/core/vec.h>

namespace inkmat {

/// The allocator of image storage: as std::allocator, except that a value-initialised float is
/// left unwritten, so that the constructor fills a large image's pages on both cores (their
/// first touch, the kernel zeroing them, is most of the cost) instead of one.
template <class T>
struct ImageAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = ImageAllocator<U>;
  };
  ImageAllocator() = default;
  template <class U>
  ImageAllocator(const ImageAllocator<U>&) noexcept {}
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0) ::new (static_cast<void*>(p)) U;
    else ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// An image's samples: a std::vector of floats with ImageAllocator.
using ImageData = std::vector<float, ImageAllocator<float>>;

class Image {
 public:
  Image() = default;
  Image(int width, int height, std::vector<std::string> channel_names, float fill = 0.0f);
  Image(const Image&) = default;
  Image& operator=(const Image&) = default;
  // A moved-from image is empty (0 x 0, no channels): stages hand their maps on by moving.
  Image(Image&& o) noexcept
      : width_(std::exchange(o.width_, 0)), height_(std::exchange(o.height_, 0)), names_(std::move(o.names_)),
        data_(std::move(o.data_)) {
    o.names_.clear();
    o.data_.clear();
  }
  Image& operator=(Image&& o) noexcept {
    if (this != &o) {
      width_ = std::exchange(o.width_, 0);
      height_ = std::exchange(o.height_, 0);
      names_ = std::move(o.names_);
      data_ = std::move(o.data_);
      o.names_.clear();
      o.data_.clear();
    }
    return *this;
  }
  static Image gray(int width, int height, float fill = 0.0f) { return Image(width, height, {"Y"}, fill); }
  static Image rgb(int width, int height, float fill = 0.0f) { return Image(width, height, {"R", "G", "B"}, fill); }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& channel_names() const { return names_; }
  bool empty() const { return width_ == 0 || height_ == 0; }
  std::size_t pixel_count() const { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }

  float& at(int x, int y, int c = 0) { return data_[index(x, y, c)]; }
  float at(int x, int y, int c = 0) const { return data_[index(x, y, c)]; }
  float* plane(int c) { return data_.data() + static_cast<std::size_t>(c) * pixel_count(); }
  const float* plane(int c) const { return data_.data() + static_cast<std::size_t>(c) * pixel_count(); }
  ImageData& data() { return data_; }
  const ImageData& data() const { return data_; }

  Vec3 rgb_at(int x, int y) const;  // channels 0..2 (a gray image repeats channel 0)
  void set_rgb(int x, int y, const Vec3& v);

  /// Bilinear sample at continuous coordinates (u,v) in [0,1)^2, u to the right, v *upwards*
  /// (texture convention: v = 0 is the bottom row). Wraps around (tileable maps).
  Vec3 sample_rgb_wrap(double u, double v) const;

  bool operator==(const Image& o) const = default;

 private:
  std::size_t index(int x, int y, int c) const {
    return (static_cast<std::size_t>(c) * static_cast<std::size_t>(height_) + static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }
  int width_ = 0, height_ = 0;
  std::vector<std::string> names_;
  ImageData data_;
};

}  // namespace inkmat
