// FLIP (see flip.h for the formulas and their source).
#include "stone/measure/flip.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include "stone/measure/image_metrics.h"
#include "stone/model/color.h"
#include "stone/model/error.h"

namespace stone {

namespace {

constexpr double kPi = 3.14159265358979323846;

using Channel = std::vector<double>;

struct Planes {
    int width = 0, height = 0;
    Channel c[3];
};

// Linear sRGB (D65) <-> CIE XYZ.
glm::dvec3 xyz_from_rgb(glm::dvec3 v) {
    return {0.4124564 * v.x + 0.3575761 * v.y + 0.1804375 * v.z,
            0.2126729 * v.x + 0.7151522 * v.y + 0.0721750 * v.z,
            0.0193339 * v.x + 0.1191920 * v.y + 0.9503041 * v.z};
}
glm::dvec3 rgb_from_xyz(glm::dvec3 v) {
    return {3.2404542 * v.x - 1.5371385 * v.y - 0.4985314 * v.z,
            -0.9692660 * v.x + 1.8760108 * v.y + 0.0415560 * v.z,
            0.0556434 * v.x - 0.2040259 * v.y + 1.0572252 * v.z};
}
// The reference white: XYZ of linear RGB (1, 1, 1).
const glm::dvec3 kWhite = xyz_from_rgb({1.0, 1.0, 1.0});

glm::dvec3 ycxcz_from_rgb(glm::dvec3 rgb) {
    const glm::dvec3 n = xyz_from_rgb(rgb) / kWhite;
    return {116.0 * n.y - 16.0, 500.0 * (n.x - n.y), 200.0 * (n.y - n.z)};
}
glm::dvec3 rgb_from_ycxcz(glm::dvec3 v) {
    const double y = (v.x + 16.0) / 116.0;
    return rgb_from_xyz(glm::dvec3(v.y / 500.0 + y, y, y - v.z / 200.0) * kWhite);
}

// CIELAB of linear RGB, then the Hunt adjustment (chroma scaled by L / 100).
glm::dvec3 hunt_lab_from_rgb(glm::dvec3 rgb) {
    const glm::dvec3 n = xyz_from_rgb(rgb) / kWhite;
    const auto f = [](double t) {
        constexpr double d = 6.0 / 29.0;
        return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
    };
    const double L = 116.0 * f(n.y) - 16.0;
    const double a = 500.0 * (f(n.x) - f(n.y));
    const double b = 200.0 * (f(n.y) - f(n.z));
    return {L, 0.01 * L * a, 0.01 * L * b};
}

double hyab(glm::dvec3 p, glm::dvec3 q) {
    return std::fabs(p.x - q.x) + std::hypot(p.y - q.y, p.z - q.z);
}

Planes decode(const Image8& image) {
    Planes p;
    p.width = image.width;
    p.height = image.height;
    const std::size_t n = std::size_t(image.width) * image.height;
    for (Channel& c : p.c) c.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 linear(srgb_to_linear(image.rgba[4 * i] / 255.0f),
                                srgb_to_linear(image.rgba[4 * i + 1] / 255.0f),
                                srgb_to_linear(image.rgba[4 * i + 2] / 255.0f));
        const glm::dvec3 v = ycxcz_from_rgb(linear);
        for (int k = 0; k < 3; ++k) p.c[k][i] = v[k];
    }
    return p;
}

// Separable convolution with edges clamped: kx along rows, then ky along columns.
Channel convolve(const Channel& in, int w, int h, const std::vector<double>& kx,
                 const std::vector<double>& ky) {
    const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
    Channel tmp(in.size()), out(in.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0.0;
            for (int k = -rx; k <= rx; ++k)
                s += kx[k + rx] * in[std::size_t(y) * w + std::clamp(x + k, 0, w - 1)];
            tmp[std::size_t(y) * w + x] = s;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0.0;
            for (int k = -ry; k <= ry; ++k)
                s += ky[k + ry] * tmp[std::size_t(std::clamp(y + k, 0, h - 1)) * w + x];
            out[std::size_t(y) * w + x] = s;
        }
    return out;
}

// The contrast sensitivity filter of one channel: sum_j a_j sqrt(pi / b_j) exp(-pi^2 r^2 / b_j),
// r in degrees, normalised to sum 1 over the kernel's support. Each Gaussian is separable, so the
// channel is the weighted sum of one separable blur per Gaussian.
Channel csf_filter(const Channel& in, int w, int h, double ppd, const double (&a)[2],
                   const double (&b)[2], int radius) {
    std::vector<double> g[2];
    double weight[2] = {0.0, 0.0};
    for (int j = 0; j < 2; ++j) {
        if (a[j] == 0.0) continue;
        double sum = 0.0;
        for (int k = -radius; k <= radius; ++k) {
            const double x = k / ppd;
            g[j].push_back(std::exp(-kPi * kPi * x * x / b[j]));
            sum += g[j].back();
        }
        for (double& v : g[j]) v /= sum;
        weight[j] = a[j] * std::sqrt(kPi / b[j]) * sum * sum;  // the 2D kernel's total
    }
    const double total = weight[0] + weight[1];
    Channel out(in.size(), 0.0);
    for (int j = 0; j < 2; ++j) {
        if (weight[j] == 0.0) continue;
        const Channel part = convolve(in, w, h, g[j], g[j]);
        for (std::size_t i = 0; i < out.size(); ++i) out[i] += weight[j] / total * part[i];
    }
    return out;
}

// Per-pixel colour difference in [0, 1] after the spatial filter.
std::vector<double> color_difference(const Planes& r, const Planes& t, double ppd) {
    const double A[3][2] = {{1.0, 0.0}, {1.0, 0.0}, {34.1, 13.5}};
    const double B[3][2] = {{0.0047, 1e-5}, {0.0053, 1e-5}, {0.04, 0.025}};
    const int radius = int(std::ceil(3.0 * std::sqrt(0.04 / (2.0 * kPi * kPi)) * ppd));
    const int w = r.width, h = r.height;
    Channel fr[3], ft[3];
    for (int k = 0; k < 3; ++k) {
        fr[k] = csf_filter(r.c[k], w, h, ppd, A[k], B[k], radius);
        ft[k] = csf_filter(t.c[k], w, h, ppd, A[k], B[k], radius);
    }
    constexpr double qc = 0.7, pc = 0.4, pt = 0.95;
    const double cmax =
        std::pow(hyab(hunt_lab_from_rgb({0.0, 1.0, 0.0}), hunt_lab_from_rgb({0.0, 0.0, 1.0})), qc);
    const auto lab = [](const Channel* c, std::size_t i) {
        const glm::dvec3 rgb = glm::clamp(rgb_from_ycxcz({c[0][i], c[1][i], c[2][i]}), 0.0, 1.0);
        return hunt_lab_from_rgb(rgb);
    };
    std::vector<double> out(fr[0].size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double d = std::pow(hyab(lab(fr, i), lab(ft, i)), qc);
        out[i] = d < pc * cmax ? pt / (pc * cmax) * d
                               : pt + (d - pc * cmax) / (cmax - pc * cmax) * (1.0 - pt);
    }
    return out;
}

// Per-pixel feature difference in [0, 1]: edges and points of the achromatic channel.
std::vector<double> feature_difference(const Planes& r, const Planes& t, double ppd) {
    const double sigma = 0.5 * 0.082 * ppd;
    const int radius = int(std::ceil(3.0 * sigma));
    std::vector<double> g, d1, d2;
    for (int k = -radius; k <= radius; ++k) {
        const double x = k, e = std::exp(-x * x / (2.0 * sigma * sigma));
        g.push_back(e);
        d1.push_back(-x * e);
        d2.push_back((x * x / (sigma * sigma) - 1.0) * e);
    }
    // The Gaussian sums to 1; each derivative's positive weights sum to 1 and negative to -1.
    const auto normalise = [](std::vector<double>& k, bool split) {
        double pos = 0.0, neg = 0.0;
        for (double v : k) (v > 0 ? pos : neg) += v;
        for (double& v : k) v = split ? (v > 0 ? v / pos : (v < 0 ? v / -neg : 0.0)) : v / pos;
    };
    normalise(g, false);
    normalise(d1, true);
    normalise(d2, true);
    const int w = r.width, h = r.height;
    const auto features = [&](const Planes& p, Channel& edges, Channel& points) {
        Channel y(p.c[0].size());
        for (std::size_t i = 0; i < y.size(); ++i) y[i] = (p.c[0][i] + 16.0) / 116.0;
        const Channel ex = convolve(y, w, h, d1, g), ey = convolve(y, w, h, g, d1);
        const Channel px = convolve(y, w, h, d2, g), py = convolve(y, w, h, g, d2);
        edges.resize(y.size());
        points.resize(y.size());
        for (std::size_t i = 0; i < y.size(); ++i) {
            edges[i] = std::hypot(ex[i], ey[i]);
            points[i] = std::hypot(px[i], py[i]);
        }
    };
    Channel er, pr, et, pt;
    features(r, er, pr);
    features(t, et, pt);
    constexpr double qf = 0.5;
    std::vector<double> out(er.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = std::pow(
            std::max(std::fabs(er[i] - et[i]), std::fabs(pr[i] - pt[i])) / std::sqrt(2.0), qf);
    return out;
}

}  // namespace

FlipResult flip(const Image8& reference, const Image8& test, double pixelsPerDegree) {
    check_comparable(reference, test);
    if (!(pixelsPerDegree > 0.0) || !std::isfinite(pixelsPerDegree))
        throw Error("FLIP needs a positive pixels-per-degree");
    const Planes r = decode(reference), t = decode(test);
    const std::vector<double> color = color_difference(r, t, pixelsPerDegree);
    const std::vector<double> feature = feature_difference(r, t, pixelsPerDegree);
    FlipResult result;
    result.width = reference.width;
    result.height = reference.height;
    result.map.resize(color.size());
    double sum = 0.0;
    for (std::size_t i = 0; i < color.size(); ++i) {
        const double e = color[i] > 0.0 ? std::pow(color[i], 1.0 - std::min(feature[i], 1.0)) : 0.0;
        result.map[i] = float(e);
        sum += e;
    }
    result.mean = sum / double(color.size());
    return result;
}

Image8 flip_heatmap(const FlipResult& result) {
    return heatmap_image(result.map, result.width, result.height);
}

}  // namespace stone
