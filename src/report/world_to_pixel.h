#pragma once
/// The map from plot coordinates (metres, seconds, ...) to image pixels.

namespace sonarslam::report
{
/// An axis-aligned box of plot coordinates.
struct Bounds
{
  double xMin = 0, xMax = 0, yMin = 0, yMax = 0;
  bool valid = false;  ///< False until something is included.

  /// Grows the box to contain (x, y); non-finite values are ignored.
  void include(double x, double y);
  /// The box grown by `fraction` of its size on every side. A side of zero length (one point,
  /// or a horizontal series) is first widened to `minimumSpan`, centred on its value.
  Bounds padded(double fraction, double minimumSpan) const
  {
    return padded(fraction, minimumSpan, minimumSpan);
  }
  /// The same with a minimum span per axis (for plots whose axes have different units).
  Bounds padded(double fraction, double minimumSpanX, double minimumSpanY) const;
};

/// A rectangle of an image: `left`, `top` of its top-left pixel, and its size in pixels.
struct PixelRect
{
  int left = 0, top = 0, width = 0, height = 0;
};

/// A position in an image, in pixels: u to the right, v down (OpenCV's convention).
struct Pixel
{
  double u = 0, v = 0;
};

/// Affine map from plot coordinates (x to the right, y up) to pixels (u to the right, v down):
/// u = u0 + sx x, v = v0 - sy y.
class WorldToPixel
{
 public:
  /// Equal scale on both axes (a metre is as long across as up), the largest that fits
  /// `bounds` into `area`, with the bounds centred in the direction that has room to spare.
  /// This is the transform for maps: circles stay circles and angles stay true.
  static WorldToPixel equalAspect(const Bounds& bounds, const PixelRect& area);
  /// Independent scales that stretch `bounds` over the whole of `area` (for time series).
  static WorldToPixel stretched(const Bounds& bounds, const PixelRect& area);

  Pixel toPixel(double x, double y) const { return {u0_ + sx_ * x, v0_ - sy_ * y}; }
  /// The inverse of toPixel: plot coordinates (x, y) of a pixel.
  void toWorld(const Pixel& pixel, double& x, double& y) const;

  double pixelsPerUnitX() const { return sx_; }
  double pixelsPerUnitY() const { return sy_; }

  /// The plot coordinates visible in the area the transform was made for.
  const Bounds& visible() const { return visible_; }
  const PixelRect& area() const { return area_; }

 private:
  WorldToPixel(double sx, double sy, double u0, double v0, const PixelRect& area);

  double sx_, sy_, u0_, v0_;
  PixelRect area_;
  Bounds visible_;
};

}  // namespace sonarslam::report
