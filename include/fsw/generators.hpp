// Synthetic volumes with analytic values and gradients: Marschner-Lobb, a band-limited
// periodic sum of cosines, a sphere and a Gaussian blob. Each field is defined over voxel
// index coordinates (x, y, z) (sample (i, j, k) sits at (i, j, k)); value() at integer
// positions equals the generated volume's samples.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "fsw/export.hpp"
#include "fsw/volume.hpp"

namespace fsw {

class FSW_API Field {
  public:
    virtual ~Field() = default;
    virtual double value(const Vec3d& p) const = 0;
    // Gradient with respect to voxel index coordinates.
    virtual Vec3d gradient(const Vec3d& p) const = 0;
    virtual Dims dims() const = 0;
    virtual Vec3d spacing() const { return {1, 1, 1}; }
    // Samples the field at every voxel into a float32 volume; the range is set to
    // [rangeMin, rangeMax] given by the field (or the data range when unknown).
    Volume sample() const;
    // Value range used for normalization; default: computed from the samples.
    virtual bool hasKnownRange() const { return false; }
    virtual double knownMin() const { return 0; }
    virtual double knownMax() const { return 1; }
};

// Marschner-Lobb over physical x, y in [-1, 1] and z in [zMin, zMax] sampled with n[a]
// samples per axis, fM = 6, a = 0.25 by default. Values lie in [0, 1].
// Standard: n = 41^3, z in [-1, 1] (endpoints included). Extended (design.md §5):
// 41x41x80 over z in [-1, 3) (z endpoint excluded, periodic in z).
class FSW_API MarschnerLobbField : public Field {
  public:
    MarschnerLobbField(const Dims& n, double zMin, double zMax, bool zEndpointIncluded,
                       double fM = 6.0, double alpha = 0.25);
    static MarschnerLobbField standard(int n = 41);
    static MarschnerLobbField extended();
    double value(const Vec3d& p) const override;
    Vec3d gradient(const Vec3d& p) const override;
    Dims dims() const override { return n_; }
    // Physical distance per index step (dx, dy, dz); 0.05 on every axis for both presets.
    Vec3d spacing() const override;
    bool hasKnownRange() const override { return true; }
    double knownMin() const override { return 0.0; }
    double knownMax() const override { return 1.0; }
    // The analytic function at a physical point (x, y, z).
    double physicalValue(double x, double y, double z) const;
    // Physical coordinates (x, y, z) of index position p.
    Vec3d physicalPoint(const Vec3d& p) const;

  private:
    Dims n_;
    double z0_, dz_, dxy_;
    double fM_, a_;
};

// Periodic sum of cosines, every frequency strictly below Nyquist on the n-sample grid:
// f(p) = offset + sum_c amp_c cos(2 pi (k_c . p) / n + phase_c), k_c integer vectors.
class FSW_API BandLimitedField : public Field {
  public:
    struct Term {
        std::array<int, 3> k;  // integer frequency per axis, |k[a]| < n[a] / 2
        double amplitude;
        double phase;
    };
    BandLimitedField(const Dims& n, double offset, std::vector<Term> terms);
    // A deterministic default with a few terms, values in [0, 1].
    static BandLimitedField standard(const Dims& n);
    double value(const Vec3d& p) const override;
    Vec3d gradient(const Vec3d& p) const override;
    Dims dims() const override { return n_; }
    const std::vector<Term>& terms() const { return terms_; }
    bool hasKnownRange() const override { return true; }
    double knownMin() const override;
    double knownMax() const override;

  private:
    Dims n_;
    double offset_;
    std::vector<Term> terms_;
};

// Smooth sphere of radius r (voxels) at the centre: value 1 inside, 0 outside, with a
// smooth (tanh) edge of the given width. And an isotropic Gaussian exp(-|p-c|^2 / 2 sigma^2).
class FSW_API SphereField : public Field {
  public:
    SphereField(const Dims& n, double radius, double edge = 1.0);
    double value(const Vec3d& p) const override;
    Vec3d gradient(const Vec3d& p) const override;
    Dims dims() const override { return n_; }
    bool hasKnownRange() const override { return true; }

  private:
    Dims n_;
    double r_, w_;
};

// A homogeneous volume: value 1 everywhere (normalized range [0, 1]), zero gradient.
class FSW_API ConstantField : public Field {
  public:
    explicit ConstantField(const Dims& n) : n_(n) {}
    double value(const Vec3d&) const override { return 1.0; }
    Vec3d gradient(const Vec3d&) const override { return {0, 0, 0}; }
    Dims dims() const override { return n_; }
    bool hasKnownRange() const override { return true; }

  private:
    Dims n_;
};

class FSW_API GaussianField : public Field {
  public:
    GaussianField(const Dims& n, double sigma);
    double value(const Vec3d& p) const override;
    Vec3d gradient(const Vec3d& p) const override;
    Dims dims() const override { return n_; }
    bool hasKnownRange() const override { return true; }

  private:
    Dims n_;
    double sigma_;
};

}  // namespace fsw
