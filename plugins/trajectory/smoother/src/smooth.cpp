#include "mimic/smoother/smooth.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

#include "mimic/geometry/bspline.hpp"
#include "mimic/geometry/quaternion_interp.hpp"
#include "mimic/geometry/squad_samples.hpp"

namespace mimic::trajectory {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Symmetric banded matrix, half bandwidth B (the penalty order): a[i*(B+1) + k] = A(i, i+k),
// followed by n reciprocals of the pivots once factored (`inv`: a division per row instead of
// one per band entry and solved column). The bandwidth is a template argument so that the inner
// loops of the factorisation, which dominate the smoother's time, have fixed trip counts.
template <int B>
struct Banded {
  static constexpr size_t W = size_t(B) + 1;
  size_t n;
  double* a;
  double& at(size_t i, size_t k) const { return a[i * W + k]; }
  double* inv() const { return a + n * W; }
  // In-place LDL^T; returns false when not positive definite. Rows with a whole band on both
  // sides take loops of fixed length B (the same operations in the same order as `factor_row`).
  bool factor() const {
    constexpr size_t b = size_t(B);
    const size_t head = std::min(n, b), tail = std::max(head, n > b ? n - b : 0);
    for (size_t j = 0; j < head; ++j)
      if (!factor_row(j)) return false;
    for (size_t j = head; j < tail; ++j) {  // B <= j < n - B
      double d = at(j, 0);
      for (size_t k = j - b; k < j; ++k) {
        const double l = at(k, j - k);
        d -= l * l * at(k, 0);
      }
      if (!(d > 0)) return false;
      at(j, 0) = d;
      const double inv_d = inv()[j] = 1.0 / d;
      for (size_t r = 1; r <= b; ++r) {
        const size_t i = j + r;
        double s = at(j, r);
        for (size_t k = i - b; k < j; ++k) s -= at(k, i - k) * at(k, j - k) * at(k, 0);
        at(j, r) = s * inv_d;
      }
    }
    for (size_t j = tail; j < n; ++j)
      if (!factor_row(j)) return false;
    return true;
  }
  // Row j: d_j = A(j,j) - sum_k L(j,k)^2 d_k; stored: at(j,0) = d_j, at(k, j-k) = L(j,k).
  bool factor_row(size_t j) const {
    double d = at(j, 0);
    const size_t k0 = j >= size_t(B) ? j - size_t(B) : 0;
    for (size_t k = k0; k < j; ++k) {
      const double l = at(k, j - k);
      d -= l * l * at(k, 0);
    }
    if (!(d > 0)) return false;
    at(j, 0) = d;
    const double inv_d = inv()[j] = 1.0 / d;
    for (size_t r = 1; r <= size_t(B) && j + r < n; ++r) {
      const size_t i = j + r;
      double s = at(j, r);
      const size_t m0 = i >= size_t(B) ? i - size_t(B) : 0;
      for (size_t k = std::max(k0, m0); k < j; ++k) s -= at(k, i - k) * at(k, j - k) * at(k, 0);
      at(j, r) = s * inv_d;
    }
    return true;
  }
  // Solves for every column of x (n x dims, row-major) at once.
  void solve(double* x, size_t dims) const {
    if (dims == 3) return solve_columns<3>(x, dims);  // positions
    if (dims == 4) return solve_columns<4>(x, dims);  // quaternions
    solve_columns<0>(x, dims);
  }
  // D > 0: the column count as a constant, so that the column loops unroll (the same operations
  // in the same order as for D = 0, which takes `dims_any`). Rows with a whole band (all but the
  // first and the last B) take loops of fixed length B, again the same operations in the same
  // order.
  template <size_t D>
  void solve_columns(double* x, size_t dims_any) const {
    const size_t dims = D > 0 ? D : dims_any;
    constexpr size_t b = size_t(B);
    auto forward = [&](size_t i) {  // x_i -= sum_{k < i} L(i,k) x_k
      const size_t k0 = i >= b ? i - b : 0;
      for (size_t c = 0; c < dims; ++c) {
        double s = x[i * dims + c];
        for (size_t k = k0; k < i; ++k) s -= at(k, i - k) * x[k * dims + c];
        x[i * dims + c] = s;
      }
    };
    auto backward = [&](size_t ii) {  // x_ii -= sum_{r >= 1} L(ii + r, ii) x_{ii + r}
      for (size_t c = 0; c < dims; ++c) {
        double s = x[ii * dims + c];
        for (size_t r = 1; r <= b && ii + r < n; ++r) s -= at(ii, r) * x[(ii + r) * dims + c];
        x[ii * dims + c] = s;
      }
    };
    const size_t head = std::min(n, b);
    for (size_t i = 0; i < head; ++i) forward(i);
    for (size_t i = head; i < n; ++i) {  // i >= B: k = i - B .. i - 1
      const double* l = a + (i - b) * W;
      const double* xk = x + (i - b) * dims;
      for (size_t c = 0; c < dims; ++c) {
        double s = x[i * dims + c];
        for (size_t m = 0; m < b; ++m) s -= l[m * W + (b - m)] * xk[m * dims + c];
        x[i * dims + c] = s;
      }
    }
    for (size_t i = 0; i < n; ++i)
      for (size_t c = 0; c < dims; ++c) x[i * dims + c] *= inv()[i];
    const size_t tail = n > b ? n - b : 0;  // rows from `tail` on have fewer than B below
    for (size_t ii = n; ii-- > tail;) backward(ii);
    for (size_t ii = tail; ii-- > 0;) {
      const double* l = a + ii * W;
      for (size_t c = 0; c < dims; ++c) {
        double s = x[ii * dims + c];
        for (size_t r = 1; r <= b; ++r) s -= l[r] * x[(ii + r) * dims + c];
        x[ii * dims + c] = s;
      }
    }
  }
};

// A (n x (b+1)) = lambda P + diag(w), factored into `scratch`; false when not positive definite.
template <int B>
bool factor_banded(size_t n, const std::vector<double>& p, double lambda, std::span<const double> w,
                   std::vector<double>& scratch) {
  scratch.resize(n * (size_t(B) + 2));  // the band, then the pivots' reciprocals
  for (size_t i = 0; i < p.size(); ++i) scratch[i] = lambda * p[i];
  const Banded<B> a{n, scratch.data()};
  for (size_t i = 0; i < n; ++i) a.at(i, 0) += w[i];
  return a.factor();
}

double factorial(int d) {
  double f = 1;
  for (int i = 2; i <= d; ++i) f *= i;
  return f;
}

}  // namespace

double estimate_noise_sigma_mad(std::span<const double> y) {
  if (y.size() < 6) return 0.0;
  std::vector<double> d4;
  d4.reserve(y.size() - 4);
  for (size_t i = 0; i + 4 < y.size(); ++i)
    d4.push_back(std::abs(y[i] - 4 * y[i + 1] + 6 * y[i + 2] - 4 * y[i + 3] + y[i + 4]));
  return 1.4826 * median(std::move(d4)) / std::sqrt(70.0);
}

namespace {
constexpr size_t kNoiseSegment =
    128;  // 5 s at 25 Hz: short enough for the motion to stay stationary

// What every noise estimate shares: the Hann window and its energy, the gain of the first
// difference per bin, and the FFT with its plan.
struct NoiseFloorTables {
  std::vector<double> window, gain;
  double w2 = 0;
  Eigen::FFT<double> fft;
  NoiseFloorTables() : window(kNoiseSegment), gain(kNoiseSegment / 2) {
    for (size_t i = 0; i < kNoiseSegment; ++i) {
      window[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * (double(i) + 0.5) / kNoiseSegment);
      w2 += window[i] * window[i];
    }
    // |1 - e^{-i w}|^2 = 4 sin^2(w / 2), divided out of the spectrum of the differences.
    for (size_t k = 0; k < kNoiseSegment / 2; ++k)
      gain[k] = std::pow(2 * std::sin(std::numbers::pi * double(k) / kNoiseSegment), 2);
  }
};
}  // namespace

double estimate_noise_sigma(std::span<const double> y) {
  constexpr size_t kSegment = kNoiseSegment;
  constexpr double kQuantile = 0.25;
  if (y.size() < kSegment + 1) return estimate_noise_sigma_mad(y);
  // First differences: the motion's low frequencies (metres of travel) cannot leak upwards.
  std::vector<double> d(y.size() - 1);
  for (size_t i = 0; i + 1 < y.size(); ++i) d[i] = y[i + 1] - y[i];
  static thread_local NoiseFloorTables tables;  // thread_local: the FFT keeps its plans
  const std::vector<double>& window = tables.window;
  std::vector<double> seg(kSegment);
  std::vector<std::complex<double>> spectrum;
  std::vector<double> floor_values;
  for (size_t s0 = 0; s0 + kSegment <= d.size(); s0 += kSegment / 2) {
    double mean = 0;
    for (size_t i = 0; i < kSegment; ++i) mean += d[s0 + i];
    mean /= kSegment;
    for (size_t i = 0; i < kSegment; ++i) seg[i] = (d[s0 + i] - mean) * window[i];
    tables.fft.fwd(spectrum, seg);
    for (size_t k = kSegment / 4; k < kSegment / 2; ++k)
      floor_values.push_back(std::norm(spectrum[k]) / tables.w2 / tables.gain[k]);
  }
  // White noise: every periodogram value is sigma^2 times an Exp(1) variable, whose q-quantile is
  // -ln(1 - q).
  const size_t at = size_t(kQuantile * double(floor_values.size()));
  std::nth_element(floor_values.begin(), floor_values.begin() + long(at), floor_values.end());
  return std::sqrt(floor_values[at] / -std::log(1 - kQuantile));
}

void cap_noise_sigmas(std::span<double> sigma) {
  if (sigma.empty()) return;
  std::vector<double> sorted(sigma.begin(), sigma.end());
  std::sort(sorted.begin(), sorted.end());
  const double cap = sorted[(sorted.size() - 1) / 2];
  for (double& v : sigma) v = std::min(v, cap);
}

namespace {
// The penalty P = D^T D of the scaled divided differences (banded, half bandwidth = order), built
// once per piece: only lambda changes during the search.
struct Penalty {
  int order = 3;
  size_t n = 0;
  std::vector<double> p;  // banded, half bandwidth = order: p[i*(order+1) + k] = P(i, i+k)
  mutable std::vector<double> scratch;
  Penalty(std::span<const double> t, int d)
      : order(d), n(t.size()), p(t.size() * size_t(d + 1), 0.0) {
    if (n <= size_t(d)) return;
    std::vector<double> steps;
    steps.reserve(n - 1);
    for (size_t i = 1; i < n; ++i) steps.push_back(t[i] - t[i - 1]);
    const double h = median(steps);
    const double scale = factorial(d) * std::pow(h, d);
    double c[16];
    for (size_t r = 0; r + size_t(d) < n; ++r) {
      // divided difference f[t_r..t_{r+d}] = sum_j f_j / prod_{m != j} (t_j - t_m)
      for (int j = 0; j <= d; ++j) {
        double prod = 1;
        for (int m = 0; m <= d; ++m)
          if (m != j) prod *= t[r + size_t(j)] - t[r + size_t(m)];
        c[j] = scale / prod;
      }
      for (int i = 0; i <= d; ++i)
        for (int j = i; j <= d; ++j)
          p[(r + size_t(i)) * size_t(d + 1) + size_t(j - i)] += c[i] * c[j];
    }
  }
  // Factors lambda P + diag(w) into `scratch`; the solves that follow reuse it.
  void factor(std::span<const double> w, double lambda) const {
    if (n <= size_t(order)) return;
    bool ok = false;
    switch (order) {
      case 1:
        ok = factor_banded<1>(n, p, lambda, w, scratch);
        break;
      case 2:
        ok = factor_banded<2>(n, p, lambda, w, scratch);
        break;
      case 3:
        ok = factor_banded<3>(n, p, lambda, w, scratch);
        break;
      case 4:
        ok = factor_banded<4>(n, p, lambda, w, scratch);
        break;
      case 5:
        ok = factor_banded<5>(n, p, lambda, w, scratch);
        break;
      case 6:
        ok = factor_banded<6>(n, p, lambda, w, scratch);
        break;
      default:
        throw std::runtime_error("smoother: order must be 1 to 6");
    }
    if (!ok) throw std::runtime_error("smoother: the smoothing system is singular");
  }
  // z = (lambda P + diag(w))^-1 diag(w) y with the matrix of the last factor().
  void solve(std::span<const double> y, int dims, std::span<const double> w,
             std::vector<double>& z) const {
    z.assign(y.begin(), y.end());
    if (n <= size_t(order)) return;
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < dims; ++k) z[i * size_t(dims) + size_t(k)] *= w[i];
    switch (order) {
      case 1:
        return Banded<1>{n, scratch.data()}.solve(z.data(), size_t(dims));
      case 2:
        return Banded<2>{n, scratch.data()}.solve(z.data(), size_t(dims));
      case 3:
        return Banded<3>{n, scratch.data()}.solve(z.data(), size_t(dims));
      case 4:
        return Banded<4>{n, scratch.data()}.solve(z.data(), size_t(dims));
      case 5:
        return Banded<5>{n, scratch.data()}.solve(z.data(), size_t(dims));
      default:
        return Banded<6>{n, scratch.data()}.solve(z.data(), size_t(dims));
    }
  }
  void smooth(std::span<const double> y, int dims, std::span<const double> w, double lambda,
              std::vector<double>& z) const {
    factor(w, lambda);
    solve(y, dims, w, z);
  }
};
}  // namespace

std::vector<double> whittaker_smooth(std::span<const double> t, std::span<const double> y, int dims,
                                     std::span<const double> w, double lambda, int order) {
  std::vector<double> z;
  Penalty(t, order).smooth(y, dims, w, lambda, z);
  return z;
}

double whittaker_trace(size_t n, double lambda, int order) {
  // Circulant approximation: eigenvalues of D^T D are (2 sin(w/2))^(2d), w = 2 pi k / n; the mean
  // of 1 / (1 + lambda e(w)) over w in (0, pi) by the midpoint rule on a fixed grid.
  constexpr int m = 512;
  static thread_local int cached_order = -1;
  static thread_local std::vector<double> e;
  if (cached_order != order) {
    e.resize(m);
    for (int k = 0; k < m; ++k)
      e[size_t(k)] = std::pow(2 * std::sin(std::numbers::pi * (k + 0.5) / m / 2), 2 * order);
    cached_order = order;
  }
  double s = 0;
  for (int k = 0; k < m; ++k) s += 1.0 / (1.0 + lambda * e[size_t(k)]);
  return double(n) * s / m;
}

namespace {

// One SURE search: data y (n x dims) with its noise per dimension; the smoothed values at the
// chosen lambda go to *z_out when given.
struct SureProblem {
  std::span<const double> y;
  int dims = 0;
  std::span<const double> sigma;
  std::vector<double>* z_out = nullptr;
};

// RSS / sigma^2 summed over the dimensions: SURE = this + 2 dims tr(H) (Stein's unbiased risk
// estimate).
double weighted_rss(const SureProblem& pb, std::span<const double> w,
                    const std::vector<double>& z) {
  const size_t dims = size_t(pb.dims);
  double rss = 0;
  for (size_t k = 0; k < dims; ++k) {
    double s = 0;
    for (size_t i = 0; i < w.size(); ++i) {
      const double r = pb.y[i * dims + k] - z[i * dims + k];
      s += w[i] * r * r;
    }
    rss += s / (pb.sigma[k] * pb.sigma[k]);
  }
  return rss;
}

// The natural cubic spline through (x_i, v_i), x strictly increasing, at least two knots: second
// derivatives m_i from the tridiagonal system h_{i-1} m_{i-1} + 2 (h_{i-1} + h_i) m_i +
// h_i m_{i+1} = 6 (s_i - s_{i-1}) (s_i the slope of interval i), m = 0 at both ends.
class NaturalSpline {
 public:
  NaturalSpline(std::vector<double> x, std::vector<double> v)
      : x_(std::move(x)), v_(std::move(v)), m_(x_.size(), 0.0) {
    const size_t k = x_.size();
    if (k < 3) return;                         // a line: m = 0
    std::vector<double> c(k, 0.0), r(k, 0.0);  // Thomas algorithm: the forward sweep
    for (size_t i = 1; i + 1 < k; ++i) {
      const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
      const double rhs = 6 * ((v_[i + 1] - v_[i]) / h1 - (v_[i] - v_[i - 1]) / h0);
      const double diag = 2 * (h0 + h1) - h0 * c[i - 1];
      c[i] = h1 / diag;
      r[i] = (rhs - h0 * r[i - 1]) / diag;
    }
    for (size_t i = k - 1; i-- > 1;) m_[i] = r[i] - c[i] * m_[i + 1];
  }
  double operator()(double t) const {  // the cubic of the interval holding t (the end ones beyond)
    const size_t j = size_t(std::upper_bound(x_.begin() + 1, x_.end() - 1, t) - x_.begin()) - 1;
    const double h = x_[j + 1] - x_[j], a = x_[j + 1] - t, b = t - x_[j];
    return (m_[j] * a * a * a + m_[j + 1] * b * b * b) / (6 * h) + (v_[j] / h - m_[j] * h / 6) * a +
           (v_[j + 1] / h - m_[j + 1] * h / 6) * b;
  }

 private:
  std::vector<double> x_, v_, m_;
};

// The minimum of a unimodal function on [lo, hi] by golden-section search, to within 1e-4.
template <typename F>
double golden_minimum(F&& f, double lo, double hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = f(x1), f2 = f(x2);
  while (hi - lo > 1e-4) {
    if (f1 < f2)
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = f(x1);
    else
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = f(x2);
  }
  return f1 < f2 ? x1 : x2;
}

// The lambda minimising SURE for each of several problems that share the times, the weights and
// the order, hence the matrix lambda P + diag(w).
//
// First a grid over x = log10(lambda), step 1, on which each matrix is factored once for every
// problem. It is walked outwards from kStart and ends where no problem can improve any more: RSS
// never falls as lambda grows (the fit term of a penalised least-squares problem is monotone in
// the penalty's weight), so once RSS alone exceeds the best SURE no larger lambda can win, and
// SURE >= 2 dims tr(H), which grows as lambda falls, bounds every smaller one. Two grid points
// stay on either side of each problem's best. The best grid point is the one the whole grid
// [kLo, kHi] would give.
//
// Then each problem's own search within a decade of its best grid point, on a model of SURE:
// the natural cubic spline of log RSS through the points evaluated so far, plus the trace term,
// which is exact and cheap (whittaker_trace). RSS grows like a power of lambda past the
// minimum, so SURE itself is far from a parabola over a decade (a parabola through the best grid
// point and its neighbours misses the minimum by a quarter decade on the synthetic spray path)
// while log RSS is smooth in log lambda. Each step evaluates SURE where the model is lowest and
// adds the point; the search stops when that place is within kTol of a point evaluated already
// (two or three evaluations on the spray paths), after kMaxEvals at most. A minimum at the
// grid's end first adds the point a step beyond. The smoothed values of the lowest evaluation
// are kept, not solved again.
class SureSearch {
 public:
  static constexpr int kLo = -3, kHi = 9, kStart = 1, kMaxEvals = 5;
  static constexpr double kTol = 0.01;

  SureSearch(const Penalty& pen, std::span<const double> w, std::span<const SureProblem> problems)
      : pen_(pen), w_(w), pb_(problems), best_(problems.size()) {
    for (auto& b : best_) b.rss.assign(size_t(kHi - kLo + 1), 0.0);
    evaluated_.assign(size_t(kHi - kLo + 1), 0);
  }

  std::vector<double> run() {
    walk_grid();
    std::vector<double> chosen(pb_.size());
    for (size_t j = 0; j < pb_.size(); ++j) {
      refine(j);
      Best& b = best_[j];
      chosen[j] = std::pow(10.0, b.x);
      if (!pb_[j].z_out) continue;
      if (b.z.empty())  // no finite risk anywhere: the smoothing at lambda = 1
        pen_.smooth(pb_[j].y, pb_[j].dims, w_, chosen[j], *pb_[j].z_out);
      else
        std::swap(*pb_[j].z_out, b.z);
    }
    return chosen;
  }

 private:
  struct Best {
    double risk = 1e300, x = 0;
    std::vector<double> z, rss;  // rss: on the grid, [l - kLo]
  };

  double trace(double x) const { return whittaker_trace(pen_.n, std::pow(10.0, x), pen_.order); }
  // Keeps problem j's smoothing z at x when its SURE is the lowest so far; returns RSS/sigma^2.
  double consider(size_t j, double x, std::vector<double>& z) {
    const double rss = weighted_rss(pb_[j], w_, z), r = rss + 2.0 * pb_[j].dims * trace(x);
    if (r < best_[j].risk) best_[j].risk = r, best_[j].x = x, std::swap(z, best_[j].z);
    return rss;
  }
  void evaluate_grid(int l) {
    pen_.factor(w_, std::pow(10.0, l));
    evaluated_[size_t(l - kLo)] = 1;
    for (size_t j = 0; j < pb_.size(); ++j) {
      pen_.solve(pb_[j].y, pb_[j].dims, w_, z_);
      best_[j].rss[size_t(l - kLo)] = consider(j, l, z_);
    }
  }
  void walk_grid() {
    for (int l = kStart; l <= kHi; ++l) {
      evaluate_grid(l);
      bool done = true;
      for (const Best& b : best_) done = done && l >= b.x + 2 && b.rss[size_t(l - kLo)] > b.risk;
      if (done) break;
    }
    for (int l = kStart - 1; l >= kLo; --l) {
      const double tr = trace(l);
      bool done = true;
      for (size_t j = 0; j < pb_.size(); ++j)
        done = done && l < best_[j].x - 2 && 2.0 * pb_[j].dims * tr > best_[j].risk;
      if (done) break;
      evaluate_grid(l);
    }
  }
  double smooth_at(size_t j, double x) {
    pen_.smooth(pb_[j].y, pb_[j].dims, w_, std::pow(10.0, x), z_);
    return consider(j, x, z_);
  }
  void refine(size_t j) {
    Best& b = best_[j];
    if (b.z.empty()) return;  // no finite risk on the grid
    std::vector<double> x, log_rss;
    auto usable = [](double rss) { return rss > 0 && std::isfinite(rss); };
    for (int l = kLo; l <= kHi; ++l) {
      if (!evaluated_[size_t(l - kLo)]) continue;
      if (!usable(b.rss[size_t(l - kLo)])) return;
      x.push_back(l), log_rss.push_back(std::log(b.rss[size_t(l - kLo)]));
    }
    if (b.x == kLo || b.x == kHi) {
      const bool low = b.x == kLo;
      const double out = low ? kLo - 1 : kHi + 1, rss = smooth_at(j, out);
      if (!usable(rss)) return;
      x.insert(low ? x.begin() : x.end(), out);
      log_rss.insert(low ? log_rss.begin() : log_rss.end(), std::log(rss));
    }
    const double lo = std::max(x.front(), b.x - 1), hi = std::min(x.back(), b.x + 1);
    const double dims = pb_[j].dims;
    for (int e = 0; e < kMaxEvals; ++e) {
      const NaturalSpline s(x, log_rss);
      const double u =
          golden_minimum([&](double t) { return std::exp(s(t)) + 2.0 * dims * trace(t); }, lo, hi);
      const auto at = std::lower_bound(x.begin(), x.end(), u);
      if ((at != x.end() && *at - u < kTol) || (at != x.begin() && u - *(at - 1) < kTol)) return;
      const double rss = smooth_at(j, u);
      if (!usable(rss)) return;
      log_rss.insert(log_rss.begin() + (at - x.begin()), std::log(rss));
      x.insert(at, u);
    }
  }

  const Penalty& pen_;
  std::span<const double> w_;
  std::span<const SureProblem> pb_;
  std::vector<Best> best_;
  std::vector<char> evaluated_;
  std::vector<double> z_;
};

std::vector<double> choose_lambdas_sure(const Penalty& pen, std::span<const double> w,
                                        std::span<const SureProblem> problems) {
  return SureSearch(pen, w, problems).run();
}

}  // namespace

double choose_lambda_sure(std::span<const double> t, std::span<const double> y, int dims,
                          std::span<const double> w, std::span<const double> sigma, int order,
                          std::vector<double>* z_out) {
  const SureProblem pb{y, dims, sigma, z_out};
  return choose_lambdas_sure(Penalty(t, order), w, {&pb, 1})[0];
}

namespace {

std::vector<TrajectorySample> thesis_piece(std::span<const TrajectorySample> in,
                                           const SmoothOptions& opt) {
  const size_t n = in.size();
  std::vector<Eigen::Vector3d> p(n);
  std::vector<Eigen::Quaterniond> q(n);
  for (size_t i = 0; i < n; ++i) p[i] = in[i].position_mm, q[i] = in[i].orientation;
  const BSplineCurve curve = thesis_bspline(p, opt.decimate);
  const std::vector<double> u = chord_length_parameters(p);  // u_eval (§4.4.1.1)
  std::vector<double> v(n);                                  // eq. 4.24 on the original points
  for (size_t i = 0; i + 1 < n; ++i)
    v[i] = (p[i + 1] - p[i]).norm() / std::max(1e-12, in[i + 1].t_s - in[i].t_s);
  v[n - 1] = n > 1 ? v[n - 2] : 0.0;
  std::vector<Eigen::Quaterniond> qf =
      opt.orientation == OrientationSmoothing::none ? q : squad_filter(q, opt.squad_weight);
  const int k = std::max(1, opt.oversample);
  const std::vector<Eigen::Quaterniond> qs = squad_samples(qf, k);
  std::vector<double> ue;
  ue.reserve((n - 1) * size_t(k) + 1);
  for (size_t i = 0; i + 1 < n; ++i)
    for (int j = 0; j < k; ++j) ue.push_back(u[i] + (u[i + 1] - u[i]) * j / k);
  ue.push_back(u[n - 1]);
  const auto pos = curve.evaluate(ue);
  std::vector<TrajectorySample> out;
  out.reserve(ue.size());
  for (size_t i = 0; i + 1 < n; ++i)
    for (int j = 0; j < k; ++j) {
      const double a = double(j) / k;
      TrajectorySample s;
      s.frame = j == 0 ? in[i].frame : -1;
      s.t_s = in[i].t_s + a * (in[i + 1].t_s - in[i].t_s);
      s.position_mm = pos[out.size()];
      s.orientation = qs[out.size()];
      s.speed_mm_s = v[i] + a * (v[i + 1] - v[i]);
      s.source = SampleSource::smoothed;
      out.push_back(s);
    }
  TrajectorySample last;
  last.frame = in[n - 1].frame;
  last.t_s = in[n - 1].t_s;
  last.position_mm = pos.back();
  last.orientation = qf.back();
  last.speed_mm_s = v[n - 1];
  last.source = SampleSource::smoothed;
  out.push_back(last);
  return out;
}

// A piece as the penalised least squares sees it: times, weights, positions (n x 3) and
// quaternion components (n x 4, signs made consistent).
struct PieceData {
  std::vector<double> t, w, y, yq;
  std::vector<Eigen::Quaterniond> q;
};

PieceData piece_data(std::span<const TrajectorySample> in) {
  const size_t n = in.size();
  PieceData d;
  d.t.resize(n), d.w.resize(n), d.y.resize(n * 3), d.yq.resize(n * 4), d.q.resize(n);
  for (size_t i = 0; i < n; ++i) d.q[i] = in[i].orientation.normalized();
  make_signs_consistent(d.q);
  for (size_t i = 0; i < n; ++i) {
    d.t[i] = in[i].t_s;
    // Filled samples are interpolations of two measurements, not measurements: they barely pull.
    d.w[i] = in[i].source == SampleSource::filled ? 1e-3 : 1.0;
    for (int k = 0; k < 3; ++k) d.y[i * 3 + size_t(k)] = in[i].position_mm[k];
    for (int k = 0; k < 4; ++k) d.yq[i * 4 + size_t(k)] = d.q[i].coeffs()[k];
  }
  return d;
}

// The noise per dimension of `data` (n x dims), from the tracked samples only (a filled run is
// a straight line, no noise), floored at `least`; each capped at the median over the dimensions:
// a fast motion along one axis (the swing of a spray pass) can still raise that axis's noise
// floor, and a noise estimate too low only smooths less, one too high smooths the motion away.
std::vector<double> noise_sigmas(std::span<const TrajectorySample> in,
                                 const std::vector<double>& data, int dims, double least) {
  std::vector<double> sigma(static_cast<size_t>(dims)), c;
  c.reserve(in.size());
  for (int k = 0; k < dims; ++k) {
    c.clear();
    for (size_t i = 0; i < in.size(); ++i)
      if (in[i].source != SampleSource::filled) c.push_back(data[i * size_t(dims) + size_t(k)]);
    sigma[size_t(k)] = std::max(least, estimate_noise_sigma(c));
  }
  cap_noise_sigmas(sigma);
  return sigma;
}

// Smoothed orientations: Squad, or the smoothed quaternion components renormalised.
std::vector<Eigen::Quaterniond> orientations(const PieceData& d, const std::vector<double>& zq,
                                             const SmoothOptions& opt) {
  if (opt.orientation == OrientationSmoothing::squad) return squad_filter(d.q, opt.squad_weight);
  std::vector<Eigen::Quaterniond> qf(d.q.size());
  for (size_t i = 0; i < qf.size(); ++i)
    qf[i] =
        Eigen::Quaterniond(zq[i * 4 + 3], zq[i * 4 + 0], zq[i * 4 + 1], zq[i * 4 + 2]).normalized();
  return qf;
}

// k samples per interval on the cubic Hermite curve through the smoothed positions p (tangents:
// central differences in time), with the speed of its derivative; orientations: the samples of
// the Squad spline through the smoothed ones at the same parameters (squad_samples).
std::vector<TrajectorySample> hermite_resample(std::span<const TrajectorySample> in,
                                               const std::vector<double>& t,
                                               const std::vector<Eigen::Vector3d>& p,
                                               const std::vector<Eigen::Quaterniond>& qs, int k) {
  const size_t n = p.size();
  std::vector<Eigen::Vector3d> m(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    m[i] = b > a ? Eigen::Vector3d((p[b] - p[a]) / std::max(1e-12, t[b] - t[a]))
                 : Eigen::Vector3d::Zero();
  }
  std::vector<TrajectorySample> out;
  out.reserve((n - 1) * size_t(k) + 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    for (int j = 0; j < k; ++j) {
      const double a = double(j) / k;
      const double h00 = 2 * a * a * a - 3 * a * a + 1, h10 = a * a * a - 2 * a * a + a,
                   h01 = -2 * a * a * a + 3 * a * a, h11 = a * a * a - a * a;
      const double d00 = 6 * a * a - 6 * a, d10 = 3 * a * a - 4 * a + 1, d01 = -6 * a * a + 6 * a,
                   d11 = 3 * a * a - 2 * a;
      TrajectorySample s;
      s.frame = j == 0 ? in[i].frame : -1;
      s.t_s = t[i] + a * h;
      s.position_mm = h00 * p[i] + h10 * h * m[i] + h01 * p[i + 1] + h11 * h * m[i + 1];
      const Eigen::Vector3d vel =
          (d00 * p[i] + d01 * p[i + 1]) / std::max(1e-12, h) + d10 * m[i] + d11 * m[i + 1];
      s.speed_mm_s = vel.norm();
      s.orientation = qs[out.size()];
      s.source = SampleSource::smoothed;
      out.push_back(s);
    }
  }
  TrajectorySample last;
  last.frame = in[n - 1].frame;
  last.t_s = t[n - 1];
  last.position_mm = p[n - 1];
  last.orientation = qs.back();
  last.speed_mm_s = m[n - 1].norm();
  last.source = SampleSource::smoothed;
  out.push_back(last);
  return out;
}

std::vector<TrajectorySample> time_spline_piece(std::span<const TrajectorySample> in,
                                                const SmoothOptions& opt) {
  const size_t n = in.size();
  const PieceData d = piece_data(in);
  std::vector<double> z = d.y, zq = d.yq;
  if (n >= size_t(opt.order + 3)) {
    const std::vector<double> sp =
        opt.noise_mm > 0 ? std::vector<double>(3, opt.noise_mm) : noise_sigmas(in, d.y, 3, 1e-4);
    std::vector<SureProblem> problems{{d.y, 3, sp, &z}};
    std::vector<double> sq;
    if (opt.orientation == OrientationSmoothing::spline) {
      // quaternion components move by about half the rotation angle
      sq = opt.noise_deg > 0
               ? std::vector<double>(4, opt.noise_deg * std::numbers::pi / 180.0 / 2.0)
               : noise_sigmas(in, d.yq, 4, 1e-6);
      problems.push_back({d.yq, 4, sq, &zq});
    }
    choose_lambdas_sure(Penalty(d.t, opt.order), d.w, problems);
  }
  std::vector<Eigen::Vector3d> p(n);
  for (size_t i = 0; i < n; ++i) p[i] = {z[i * 3], z[i * 3 + 1], z[i * 3 + 2]};
  const int k = std::max(1, opt.oversample);
  return hermite_resample(in, d.t, p, squad_samples(orientations(d, zq, opt), k), k);
}

}  // namespace

std::vector<TrajectorySample> smooth_piece(std::span<const TrajectorySample> in,
                                           const SmoothOptions& opt) {
  if (in.size() < 2 || opt.method == SmoothMethod::none) {
    std::vector<TrajectorySample> out(in.begin(), in.end());
    for (size_t i = 0; i < out.size(); ++i) {
      const size_t a = i == 0 ? 0 : i - 1, b = i + 1 == out.size() ? i : i + 1;
      out[i].speed_mm_s = b > a ? (out[b].position_mm - out[a].position_mm).norm() /
                                      std::max(1e-12, out[b].t_s - out[a].t_s)
                                : 0.0;
    }
    return out;
  }
  SmoothOptions o = opt;
  if (o.orientation == OrientationSmoothing::by_method)
    o.orientation = o.method == SmoothMethod::thesis ? OrientationSmoothing::squad
                                                     : OrientationSmoothing::spline;
  return o.method == SmoothMethod::thesis ? thesis_piece(in, o) : time_spline_piece(in, o);
}

Trajectory smooth_trajectory(const Trajectory& in, const SmoothOptions& opt) {
  Trajectory out;
  out.io = in.io;
  out.long_gaps = in.long_gaps;
  out.period_s = in.period_s / std::max(1, opt.method == SmoothMethod::none ? 1 : opt.oversample);
  out.lost_poses = in.lost_poses;
  out.filled_samples = in.filled_samples;
  out.glitch_samples = in.glitch_samples;
  out.notes = in.notes;
  for (const auto& piece : in.pieces) out.pieces.push_back(smooth_piece(piece, opt));
  return out;
}

}  // namespace mimic::trajectory
