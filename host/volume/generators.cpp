// Synthetic volumes with analytic values and gradients (Marschner-Lobb, band-limited cosines,
// sphere, Gaussian). All fields are evaluated in voxel index coordinates; gradients are with
// respect to those index coordinates.
#include "fsw/generators.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <sstream>

#include "fsw/error.hpp"

namespace fsw {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3d centreOf(const Dims& n) {
    return {0.5 * double(n[0] - 1), 0.5 * double(n[1] - 1), 0.5 * double(n[2] - 1)};
}

void checkDims(const Dims& n, const char* what) {
    for (int a = 0; a < 3; ++a) {
        if (n[a] <= 0) {
            std::ostringstream s;
            s << what << ": dimension "
              << "xyz"[a] << " is " << n[a] << " (expected a positive size)";
            throw InputError(s.str());
        }
    }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Field

Volume Field::sample() const {
    const Dims n = dims();
    Volume vol(n, ScalarType::Float32, spacing());
    const int64_t nx = n[0], ny = n[1], nz = n[2];
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, nz), [&](const tbb::blocked_range<int64_t>&
                                                                  r) {
        for (int64_t k = r.begin(); k != r.end(); ++k)
            for (int64_t j = 0; j < ny; ++j)
                for (int64_t i = 0; i < nx; ++i)
                    vol.setValueAt(vol.index(i, j, k), value({double(i), double(j), double(k)}));
    });
    if (hasKnownRange())
        vol.setRange(knownMin(), knownMax());
    else
        vol.updateRange();
    return vol;
}

// ---------------------------------------------------------------------------------------------
// Marschner-Lobb

MarschnerLobbField::MarschnerLobbField(const Dims& n, double zMin, double zMax,
                                       bool zEndpointIncluded, double fM, double alpha)
    : n_(n), z0_(zMin), fM_(fM), a_(alpha) {
    checkDims(n, "Marschner-Lobb");
    if (n[0] < 2 || n[1] < 2 || (zEndpointIncluded && n[2] < 2)) {
        std::ostringstream s;
        s << "Marschner-Lobb: dims " << n[0] << "x" << n[1] << "x" << n[2]
          << " too small (expected at least 2 samples per axis whose endpoints are included)";
        throw InputError(s.str());
    }
    if (!(zMax > zMin) || !std::isfinite(zMin) || !std::isfinite(zMax)) {
        std::ostringstream s;
        s << "Marschner-Lobb: z range [" << zMin << ", " << zMax
          << "] is empty (expected finite zMin < zMax)";
        throw InputError(s.str());
    }
    if (!std::isfinite(fM) || !std::isfinite(alpha) || alpha < 0) {
        std::ostringstream s;
        s << "Marschner-Lobb: fM = " << fM << ", alpha = " << alpha
          << " (expected finite values, alpha >= 0)";
        throw InputError(s.str());
    }
    dxy_ = 2.0 / double(n[0] - 1);
    dz_ = (zMax - zMin) / double(zEndpointIncluded ? n[2] - 1 : n[2]);
}

MarschnerLobbField MarschnerLobbField::standard(int n) {
    return MarschnerLobbField({n, n, n}, -1.0, 1.0, true);
}

MarschnerLobbField MarschnerLobbField::extended() {
    return MarschnerLobbField({41, 41, 80}, -1.0, 3.0, false);
}

Vec3d MarschnerLobbField::spacing() const {
    return {dxy_, 2.0 / double(n_[1] - 1), dz_};
}

Vec3d MarschnerLobbField::physicalPoint(const Vec3d& p) const {
    const Vec3d s = spacing();
    return {-1.0 + s[0] * p[0], -1.0 + s[1] * p[1], z0_ + s[2] * p[2]};
}

double MarschnerLobbField::physicalValue(double x, double y, double z) const {
    const double r = std::sqrt(x * x + y * y);
    const double rho = std::cos(2.0 * kPi * fM_ * std::cos(kPi * r / 2.0));
    return (1.0 - std::sin(kPi * z / 2.0) + a_ * (1.0 + rho)) / (2.0 * (1.0 + a_));
}

double MarschnerLobbField::value(const Vec3d& p) const {
    const Vec3d q = physicalPoint(p);
    return physicalValue(q[0], q[1], q[2]);
}

Vec3d MarschnerLobbField::gradient(const Vec3d& p) const {
    const Vec3d q = physicalPoint(p);
    const Vec3d s = spacing();
    const double x = q[0], y = q[1], z = q[2];
    const double r = std::sqrt(x * x + y * y);
    const double norm = 1.0 / (2.0 * (1.0 + a_));
    // d rho / dr = sin(2 pi fM cos(pi r / 2)) * pi^2 fM sin(pi r / 2); divided by r for the
    // x / r and y / r factors, with sin(pi r / 2) / r -> pi / 2 at r = 0.
    const double h = kPi * r / 2.0;
    const double sincTerm = (r < 1e-6) ? (kPi / 2.0) * (1.0 - h * h / 6.0) : std::sin(h) / r;
    const double drhoOverR = std::sin(2.0 * kPi * fM_ * std::cos(h)) * kPi * kPi * fM_ * sincTerm;
    const double gx = norm * a_ * drhoOverR * x;
    const double gy = norm * a_ * drhoOverR * y;
    const double gz = -norm * (kPi / 2.0) * std::cos(kPi * z / 2.0);
    return {gx * s[0], gy * s[1], gz * s[2]};
}

// ---------------------------------------------------------------------------------------------
// Band-limited sum of cosines

BandLimitedField::BandLimitedField(const Dims& n, double offset, std::vector<Term> terms)
    : n_(n), offset_(offset), terms_(std::move(terms)) {
    checkDims(n, "band-limited field");
    if (!std::isfinite(offset)) throw InputError("band-limited field: offset is not finite");
    for (std::size_t c = 0; c < terms_.size(); ++c) {
        const Term& t = terms_[c];
        for (int a = 0; a < 3; ++a) {
            // Strictly below Nyquist: |k| < n / 2  <=>  2 |k| < n.
            if (2 * std::llabs(static_cast<long long>(t.k[a])) >= static_cast<long long>(n[a])) {
                std::ostringstream s;
                s << "band-limited field: terms[" << c << "].k[" << a << "] = " << t.k[a]
                  << " is not strictly below Nyquist for " << n[a] << " samples (expected |k| < "
                  << 0.5 * double(n[a]) << ")";
                throw InputError(s.str());
            }
        }
        if (!std::isfinite(t.amplitude) || !std::isfinite(t.phase)) {
            std::ostringstream s;
            s << "band-limited field: terms[" << c << "] has a non-finite amplitude or phase";
            throw InputError(s.str());
        }
    }
}

BandLimitedField BandLimitedField::standard(const Dims& n) {
    checkDims(n, "band-limited field");
    // Highest frequency strictly below Nyquist per axis.
    int kmax[3];
    for (int a = 0; a < 3; ++a) kmax[a] = int((n[a] - 1) / 2);
    auto lim = [&](int a, int k) { return k > kmax[a] ? kmax[a] : k; };
    std::vector<Term> terms;
    // A low mixed-axis term and a medium mixed-axis term ...
    terms.push_back({{lim(0, 1), lim(1, 1), lim(2, 1)}, 0.20, 0.3});
    terms.push_back({{lim(0, 3), -lim(1, 2), lim(2, 2)}, 0.12, 1.1});
    // ... and one term per axis at the highest frequency below Nyquist, where there is one.
    const double phases[3] = {2.0, 0.7, 1.9};
    for (int a = 0; a < 3; ++a) {
        if (kmax[a] < 1) continue;
        Term t{{0, 0, 0}, 0.06, phases[a]};
        t.k[a] = kmax[a];
        terms.push_back(t);
    }
    return BandLimitedField(n, 0.5, std::move(terms));
}

double BandLimitedField::value(const Vec3d& p) const {
    double v = offset_;
    for (const Term& t : terms_) {
        double th = t.phase;
        for (int a = 0; a < 3; ++a) th += 2.0 * kPi * double(t.k[a]) * p[a] / double(n_[a]);
        v += t.amplitude * std::cos(th);
    }
    return v;
}

Vec3d BandLimitedField::gradient(const Vec3d& p) const {
    Vec3d g{0, 0, 0};
    for (const Term& t : terms_) {
        double th = t.phase;
        for (int a = 0; a < 3; ++a) th += 2.0 * kPi * double(t.k[a]) * p[a] / double(n_[a]);
        const double s = -t.amplitude * std::sin(th);
        for (int a = 0; a < 3; ++a) g[a] += s * 2.0 * kPi * double(t.k[a]) / double(n_[a]);
    }
    return g;
}

double BandLimitedField::knownMin() const {
    double s = 0;
    for (const Term& t : terms_) s += std::fabs(t.amplitude);
    return offset_ - s;
}

double BandLimitedField::knownMax() const {
    double s = 0;
    for (const Term& t : terms_) s += std::fabs(t.amplitude);
    return offset_ + s;
}

// ---------------------------------------------------------------------------------------------
// Sphere and Gaussian

SphereField::SphereField(const Dims& n, double radius, double edge) : n_(n), r_(radius), w_(edge) {
    checkDims(n, "sphere");
    if (!(radius >= 0) || !std::isfinite(radius) || !(edge > 0) || !std::isfinite(edge)) {
        std::ostringstream s;
        s << "sphere: radius " << radius << ", edge " << edge
          << " (expected radius >= 0 and edge > 0)";
        throw InputError(s.str());
    }
}

double SphereField::value(const Vec3d& p) const {
    const Vec3d c = centreOf(n_);
    const double dx = p[0] - c[0], dy = p[1] - c[1], dz = p[2] - c[2];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    return 0.5 * (1.0 - std::tanh((d - r_) / w_));
}

Vec3d SphereField::gradient(const Vec3d& p) const {
    const Vec3d c = centreOf(n_);
    const double dx = p[0] - c[0], dy = p[1] - c[1], dz = p[2] - c[2];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (d == 0) return {0, 0, 0};
    const double t = std::tanh((d - r_) / w_);
    const double dvdd = -0.5 * (1.0 - t * t) / w_;
    const double f = dvdd / d;
    return {f * dx, f * dy, f * dz};
}

GaussianField::GaussianField(const Dims& n, double sigma) : n_(n), sigma_(sigma) {
    checkDims(n, "Gaussian");
    if (!(sigma > 0) || !std::isfinite(sigma)) {
        std::ostringstream s;
        s << "Gaussian: sigma is " << sigma << " (expected a positive finite number)";
        throw InputError(s.str());
    }
}

double GaussianField::value(const Vec3d& p) const {
    const Vec3d c = centreOf(n_);
    const double dx = p[0] - c[0], dy = p[1] - c[1], dz = p[2] - c[2];
    return std::exp(-(dx * dx + dy * dy + dz * dz) / (2.0 * sigma_ * sigma_));
}

Vec3d GaussianField::gradient(const Vec3d& p) const {
    const Vec3d c = centreOf(n_);
    const double dx = p[0] - c[0], dy = p[1] - c[1], dz = p[2] - c[2];
    const double v = std::exp(-(dx * dx + dy * dy + dz * dz) / (2.0 * sigma_ * sigma_));
    const double f = -v / (sigma_ * sigma_);
    return {f * dx, f * dy, f * dz};
}

}  // namespace fsw
