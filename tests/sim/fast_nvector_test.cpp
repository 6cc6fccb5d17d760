// airsusp's serial N_Vector kernels and dense LU solver against SUNDIALS' own: every
// overridden operation on random vectors of several lengths, the solver against Eigen and
// SUNLinSol_Dense, and CVODE runs that must not change by a bit when they are swapped in.

#include "sim/fast_nvector.hpp"

#include <cvode/cvode.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "sim/dense_lu_solver.hpp"

namespace airsusp {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
const std::vector<sunindextype> kLengths = {1, 2, 3, 4, 5, 6, 7, 8, 13, 64, 1000};

struct Context {
  SUNContext ctx = nullptr;
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
};

/// An owned N_Vector.
struct Vec {
  N_Vector v = nullptr;
  explicit Vec(N_Vector vector) : v(vector) {}
  ~Vec() {
    if (v != nullptr) N_VDestroy(v);
  }
  Vec(const Vec&) = delete;
  Vec& operator=(const Vec&) = delete;
  Vec(Vec&& other) noexcept : v(other.v) { other.v = nullptr; }
  double* data() const { return N_VGetArrayPointer(v); }
  sunindextype size() const { return N_VGetLength(v); }
};

/// The same random values in a stock serial vector and in a fast one.
struct Pair {
  Vec stock;
  Vec fast;
  Pair(sunindextype n, SUNContext ctx)
      : stock(N_VNew_Serial(n, ctx)), fast(airsusp::sim::new_fast_serial_vector(n, ctx)) {}
  void set(const std::vector<double>& values) const {
    for (std::size_t i = 0; i < values.size(); ++i) {
      stock.data()[i] = values[i];
      fast.data()[i] = values[i];
    }
  }
};

class Random {
 public:
  explicit Random(unsigned seed) : engine_(seed) {}
  /// Components of mixed sign and magnitude (10^-6..10^3), a few exactly 0 if asked.
  std::vector<double> values(sunindextype n, bool with_zeros = false) {
    std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-6, 3);
    std::uniform_int_distribution<int> one_in_five(0, 4);
    std::vector<double> v(static_cast<std::size_t>(n));
    for (auto& x : v) {
      x = mantissa(engine_) * std::pow(10.0, exponent(engine_));
      if (with_zeros && one_in_five(engine_) == 0) x = 0.0;
    }
    return v;
  }
  std::vector<double> positive(sunindextype n) {
    auto v = values(n);
    for (auto& x : v) x = std::fabs(x) + 1e-3;
    return v;
  }
  double scalar() { return std::uniform_real_distribution<double>(-3.0, 3.0)(engine_); }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

/// Bit-for-bit equality of two arrays.
::testing::AssertionResult same_bits(const double* a, const double* b, sunindextype n) {
  if (std::memcmp(a, b, sizeof(double) * static_cast<std::size_t>(n)) == 0) {
    return ::testing::AssertionSuccess();
  }
  for (sunindextype i = 0; i < n; ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) {
      return ::testing::AssertionFailure()
             << "component " << i << " of " << n << ": " << a[i] << " vs " << b[i];
    }
  }
  return ::testing::AssertionFailure();
}

::testing::AssertionResult same_bits(const Pair& p) {
  return same_bits(p.stock.data(), p.fast.data(), p.stock.size());
}

/// A reduction of n terms agrees within n ulp of the sum of the terms' magnitudes.
void expect_close_reduction(double stock, double fast, double magnitude, sunindextype n) {
  EXPECT_LE(std::fabs(stock - fast), static_cast<double>(n) * kEps * magnitude)
      << "stock " << stock << " fast " << fast << " n " << n;
}

class FastNVector : public ::testing::Test {
 protected:
  Context context;
  Random random{20240611};
};

TEST_F(FastNVector, KeepsSerialIdentityAndClonesInheritTheKernels) {
  Pair p(6, context.ctx);
  EXPECT_EQ(N_VGetVectorID(p.fast.v), SUNDIALS_NVEC_SERIAL);
  EXPECT_EQ(N_VGetLength(p.fast.v), 6);
  EXPECT_NE(p.fast.v->ops->nvlinearsum, p.stock.v->ops->nvlinearsum);
  // The stock vector leaves the fused operations to the generic fallbacks.
  EXPECT_EQ(p.stock.v->ops->nvlinearcombination, nullptr);
  EXPECT_NE(p.fast.v->ops->nvlinearcombination, nullptr);
  Vec clone(N_VClone(p.fast.v));
  Vec empty_clone(N_VCloneEmpty(p.fast.v));
  EXPECT_EQ(clone.v->ops->nvlinearsum, p.fast.v->ops->nvlinearsum);
  EXPECT_EQ(clone.v->ops->nvwrmsnorm, p.fast.v->ops->nvwrmsnorm);
  EXPECT_EQ(empty_clone.v->ops->nvscaleaddmulti, p.fast.v->ops->nvscaleaddmulti);
  EXPECT_EQ(airsusp::sim::install_fast_serial_ops(nullptr), nullptr);
}

TEST_F(FastNVector, LinearSumIsBitForBitTheSerialOneForEveryCoefficientCase) {
  const std::vector<std::pair<double, double>> coefficients = {
      {1, 1},      {1, -1},  {-1, 1},  {-1, -1},    {2.5, 2.5}, {2.5, -2.5},
      {-0.3, 0.3}, {1, 0.7}, {0.7, 1}, {-1, 0.7},   {0.7, -1},  {0.3, 0.7},
      {0, 0},      {0, 1},   {1, 0},   {-1.5, 1e-8}};
  for (sunindextype n : kLengths) {
    for (auto [a, b] : coefficients) {
      for (int alias = 0; alias < 3; ++alias) {  // z distinct, z = x, z = y
        Pair x(n, context.ctx), y(n, context.ctx), z(n, context.ctx);
        x.set(random.values(n));
        y.set(random.values(n));
        N_Vector sz = alias == 1 ? x.stock.v : alias == 2 ? y.stock.v : z.stock.v;
        N_Vector fz = alias == 1 ? x.fast.v : alias == 2 ? y.fast.v : z.fast.v;
        N_VLinearSum(a, x.stock.v, b, y.stock.v, sz);
        N_VLinearSum(a, x.fast.v, b, y.fast.v, fz);
        EXPECT_TRUE(same_bits(N_VGetArrayPointer(sz), N_VGetArrayPointer(fz), n))
            << "a " << a << " b " << b << " alias " << alias << " n " << n;
      }
    }
  }
}

TEST_F(FastNVector, ElementwiseOperationsAreBitForBitTheSerialOnes) {
  for (sunindextype n : kLengths) {
    Pair x(n, context.ctx), y(n, context.ctx), z(n, context.ctx);
    const auto xs = random.values(n);
    const auto ys = random.values(n);
    const auto reset = [&] {
      x.set(xs);
      y.set(ys);
      z.set(random.values(n));
    };
    reset();
    N_VConst(0.25, z.stock.v);
    N_VConst(0.25, z.fast.v);
    EXPECT_TRUE(same_bits(z)) << "const";
    reset();
    N_VProd(x.stock.v, y.stock.v, z.stock.v);
    N_VProd(x.fast.v, y.fast.v, z.fast.v);
    EXPECT_TRUE(same_bits(z)) << "prod";
    reset();
    N_VDiv(x.stock.v, y.stock.v, z.stock.v);
    N_VDiv(x.fast.v, y.fast.v, z.fast.v);
    EXPECT_TRUE(same_bits(z)) << "div";
    for (double c : {1.0, -1.0, 0.0, 3.7}) {
      reset();
      N_VScale(c, x.stock.v, z.stock.v);
      N_VScale(c, x.fast.v, z.fast.v);
      EXPECT_TRUE(same_bits(z)) << "scale " << c;
      N_VScale(c, x.stock.v, x.stock.v);  // in place
      N_VScale(c, x.fast.v, x.fast.v);
      EXPECT_TRUE(same_bits(x)) << "scale in place " << c;
    }
    reset();
    N_VAbs(x.stock.v, z.stock.v);
    N_VAbs(x.fast.v, z.fast.v);
    EXPECT_TRUE(same_bits(z)) << "abs";
    reset();
    N_VInv(x.stock.v, z.stock.v);
    N_VInv(x.fast.v, z.fast.v);
    EXPECT_TRUE(same_bits(z)) << "inv";
    reset();
    N_VAddConst(x.stock.v, -0.75, z.stock.v);
    N_VAddConst(x.fast.v, -0.75, z.fast.v);
    EXPECT_TRUE(same_bits(z)) << "addconst";
    reset();
    N_VCompare(0.01, x.stock.v, z.stock.v);
    N_VCompare(0.01, x.fast.v, z.fast.v);
    EXPECT_TRUE(same_bits(z)) << "compare";
  }
}

TEST_F(FastNVector, InvTestAndConstrMaskAgreeWithTheSerialOnes) {
  std::uniform_int_distribution<int> constraint(-2, 2);
  for (sunindextype n : kLengths) {
    for (bool zeros : {false, true}) {
      Pair x(n, context.ctx), z(n, context.ctx), c(n, context.ctx), m(n, context.ctx);
      x.set(random.values(n, zeros));
      z.set(random.values(n));
      EXPECT_EQ(N_VInvTest(x.stock.v, z.stock.v), N_VInvTest(x.fast.v, z.fast.v));
      EXPECT_TRUE(same_bits(z)) << "invtest n " << n;

      std::vector<double> cs(static_cast<std::size_t>(n));
      for (auto& ci : cs) ci = constraint(random.engine());
      c.set(cs);
      m.set(random.values(n));
      EXPECT_EQ(N_VConstrMask(c.stock.v, x.stock.v, m.stock.v),
                N_VConstrMask(c.fast.v, x.fast.v, m.fast.v));
      EXPECT_TRUE(same_bits(m)) << "constrmask n " << n;
    }
  }
  // A one-component case that fails each constraint, and one that passes it.
  Pair c(1, context.ctx), x(1, context.ctx), m(1, context.ctx);
  for (double ci : {2.0, 1.0, -1.0, -2.0}) {
    c.set({ci});
    x.set({ci > 1.5 ? 0.0 : ci > 0 ? -1e-9 : ci > -1.5 ? 1e-9 : 0.0});
    EXPECT_EQ(N_VConstrMask(c.fast.v, x.fast.v, m.fast.v), SUNFALSE) << ci;
    EXPECT_EQ(m.fast.data()[0], 1.0);
    x.set({ci});
    EXPECT_EQ(N_VConstrMask(c.fast.v, x.fast.v, m.fast.v), SUNTRUE) << ci;
    EXPECT_EQ(m.fast.data()[0], 0.0);
  }
}

TEST_F(FastNVector, ReductionsAgreeWithTheSerialOnesWithinNUlp) {
  for (sunindextype n : kLengths) {
    Pair x(n, context.ctx), y(n, context.ctx), w(n, context.ctx), id(n, context.ctx);
    const auto xs = random.values(n);
    const auto ys = random.values(n, true);
    const auto ws = random.positive(n);
    x.set(xs);
    y.set(ys);
    w.set(ws);
    id.set(random.values(n, true));
    double abs_dot = 0.0, abs_sum = 0.0, wsq = 0.0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      abs_dot += std::fabs(xs[i] * ys[i]);
      abs_sum += std::fabs(xs[i]);
      wsq += (xs[i] * ws[i]) * (xs[i] * ws[i]);
    }
    expect_close_reduction(N_VDotProd(x.stock.v, y.stock.v), N_VDotProd(x.fast.v, y.fast.v),
                           abs_dot, n);
    expect_close_reduction(N_VL1Norm(x.stock.v), N_VL1Norm(x.fast.v), abs_sum, n);
    // √ of a sum: the relative error of the sum halves.
    const double wrms = std::sqrt(wsq / static_cast<double>(n));
    expect_close_reduction(N_VWrmsNorm(x.stock.v, w.stock.v), N_VWrmsNorm(x.fast.v, w.fast.v), wrms,
                           n);
    expect_close_reduction(N_VWrmsNormMask(x.stock.v, w.stock.v, id.stock.v),
                           N_VWrmsNormMask(x.fast.v, w.fast.v, id.fast.v), wrms, n);
    expect_close_reduction(N_VWL2Norm(x.stock.v, w.stock.v), N_VWL2Norm(x.fast.v, w.fast.v),
                           std::sqrt(wsq), n);
    expect_close_reduction(N_VWSqrSumLocal(x.stock.v, w.stock.v),
                           N_VWSqrSumLocal(x.fast.v, w.fast.v), wsq, n);
    expect_close_reduction(N_VWSqrSumMaskLocal(x.stock.v, w.stock.v, id.stock.v),
                           N_VWSqrSumMaskLocal(x.fast.v, w.fast.v, id.fast.v), wsq, n);
    expect_close_reduction(N_VDotProdLocal(x.stock.v, y.stock.v),
                           N_VDotProdLocal(x.fast.v, y.fast.v), abs_dot, n);
    expect_close_reduction(N_VL1NormLocal(x.stock.v), N_VL1NormLocal(x.fast.v), abs_sum, n);
    // Selections, not sums: exactly equal.
    EXPECT_EQ(N_VMaxNorm(x.stock.v), N_VMaxNorm(x.fast.v));
    EXPECT_EQ(N_VMaxNormLocal(x.stock.v), N_VMaxNormLocal(x.fast.v));
    EXPECT_EQ(N_VMin(x.stock.v), N_VMin(x.fast.v));
    EXPECT_EQ(N_VMinLocal(x.stock.v), N_VMinLocal(x.fast.v));
    EXPECT_EQ(N_VMinQuotient(x.stock.v, y.stock.v), N_VMinQuotient(x.fast.v, y.fast.v));
    EXPECT_EQ(N_VMinQuotientLocal(x.stock.v, y.stock.v), N_VMinQuotientLocal(x.fast.v, y.fast.v));
  }
  // No nonzero denominator: SUN_BIG_REAL; an all-zero x: zero norms.
  Pair num(3, context.ctx), den(3, context.ctx);
  num.set({1.0, 2.0, 3.0});
  den.set({0.0, 0.0, 0.0});
  EXPECT_EQ(N_VMinQuotient(num.fast.v, den.fast.v), SUN_BIG_REAL);
  EXPECT_EQ(N_VWrmsNorm(den.fast.v, num.fast.v), 0.0);
  EXPECT_EQ(N_VMaxNorm(den.fast.v), 0.0);
}

/// Vector arrays of stock vectors (fused operations unset: the generic fallback runs), of
/// stock vectors with SUNDIALS' fused serial kernels enabled, and of fast vectors.
struct Arrays {
  std::vector<Vec> stock, stock_fused, fast;
  Arrays(int count, sunindextype n, SUNContext ctx, Random& random) {
    for (int i = 0; i < count; ++i) {
      const auto v = random.values(n);
      stock.emplace_back(N_VNew_Serial(n, ctx));
      stock_fused.emplace_back(N_VNew_Serial(n, ctx));
      N_VEnableFusedOps_Serial(stock_fused.back().v, SUNTRUE);
      fast.emplace_back(airsusp::sim::new_fast_serial_vector(n, ctx));
      for (sunindextype j = 0; j < n; ++j) {
        stock.back().data()[j] = v[static_cast<std::size_t>(j)];
        stock_fused.back().data()[j] = v[static_cast<std::size_t>(j)];
        fast.back().data()[j] = v[static_cast<std::size_t>(j)];
      }
    }
  }
  static std::vector<N_Vector> raw(const std::vector<Vec>& vs, std::size_t from = 0) {
    std::vector<N_Vector> r;
    for (std::size_t i = from; i < vs.size(); ++i) r.push_back(vs[i].v);
    return r;
  }
};

/// Fallback and fast agree bit for bit; SUNDIALS' fused kernel (other rounding) within a
/// few ulp of the terms' magnitude.
void expect_array_results(const Vec& fallback, const Vec& fused, const Vec& fast, double magnitude,
                          int terms) {
  const sunindextype n = fast.size();
  EXPECT_TRUE(same_bits(fallback.data(), fast.data(), n));
  for (sunindextype i = 0; i < n; ++i) {
    EXPECT_LE(std::fabs(fused.data()[i] - fast.data()[i]), 4.0 * terms * kEps * magnitude);
  }
}

TEST_F(FastNVector, FusedOperationsMatchTheGenericFallbackAndTheSerialKernels) {
  for (sunindextype n : {1, 4, 6, 8, 100}) {
    for (int nvec : {1, 2, 3, 6}) {
      std::vector<double> c(static_cast<std::size_t>(nvec));
      for (auto& ci : c) ci = random.scalar();
      if (nvec > 2) c[1] = 1.0;  // a unit coefficient (special case of the fallback)
      // Linear combination into a separate z, and into z = X[0].
      for (bool into_first : {false, true}) {
        Arrays X(nvec, n, context.ctx, random);
        Arrays z(1, n, context.ctx, random);
        auto xs = Arrays::raw(X.stock), xf = Arrays::raw(X.stock_fused), xq = Arrays::raw(X.fast);
        N_Vector zs = into_first ? xs[0] : z.stock[0].v;
        N_Vector zf = into_first ? xf[0] : z.stock_fused[0].v;
        N_Vector zq = into_first ? xq[0] : z.fast[0].v;
        ASSERT_EQ(N_VLinearCombination(nvec, c.data(), xs.data(), zs), 0);
        ASSERT_EQ(N_VLinearCombination(nvec, c.data(), xf.data(), zf), 0);
        ASSERT_EQ(N_VLinearCombination(nvec, c.data(), xq.data(), zq), 0);
        const Vec& rs = into_first ? X.stock[0] : z.stock[0];
        const Vec& rf = into_first ? X.stock_fused[0] : z.stock_fused[0];
        const Vec& rq = into_first ? X.fast[0] : z.fast[0];
        expect_array_results(rs, rf, rq, 3.0e3 * nvec, nvec);
      }
      // Scale-add-multi, out of place and in place (Z = Y).
      for (bool in_place : {false, true}) {
        Arrays x(1, n, context.ctx, random), Y(nvec, n, context.ctx, random),
            Z(nvec, n, context.ctx, random);
        const Arrays& out = in_place ? Y : Z;
        auto ys = Arrays::raw(Y.stock), yf = Arrays::raw(Y.stock_fused), yq = Arrays::raw(Y.fast);
        auto zs = Arrays::raw(out.stock), zf = Arrays::raw(out.stock_fused),
             zq = Arrays::raw(out.fast);
        ASSERT_EQ(N_VScaleAddMulti(nvec, c.data(), x.stock[0].v, ys.data(), zs.data()), 0);
        ASSERT_EQ(N_VScaleAddMulti(nvec, c.data(), x.stock_fused[0].v, yf.data(), zf.data()), 0);
        ASSERT_EQ(N_VScaleAddMulti(nvec, c.data(), x.fast[0].v, yq.data(), zq.data()), 0);
        for (int i = 0; i < nvec; ++i) {
          expect_array_results(out.stock[i], out.stock_fused[i], out.fast[i], 3.0e3, 2);
        }
      }
      // Dot products with several vectors.
      {
        Arrays x(1, n, context.ctx, random), Y(nvec, n, context.ctx, random);
        auto ys = Arrays::raw(Y.stock), yq = Arrays::raw(Y.fast);
        std::vector<double> ds(c.size()), dq(c.size());
        ASSERT_EQ(N_VDotProdMulti(nvec, x.stock[0].v, ys.data(), ds.data()), 0);
        ASSERT_EQ(N_VDotProdMulti(nvec, x.fast[0].v, yq.data(), dq.data()), 0);
        for (int i = 0; i < nvec; ++i) {
          expect_close_reduction(ds[static_cast<std::size_t>(i)], dq[static_cast<std::size_t>(i)],
                                 1e6 * static_cast<double>(n), n);
        }
      }
    }
  }
}

TEST_F(FastNVector, VectorArrayOperationsMatchTheGenericFallbackAndTheSerialKernels) {
  for (sunindextype n : {1, 4, 6, 8, 100}) {
    for (int nvec : {1, 2, 5}) {
      std::vector<double> c(static_cast<std::size_t>(nvec));
      for (auto& ci : c) ci = random.scalar();
      for (auto [a, b] : std::vector<std::pair<double, double>>{{1, -1}, {2.5, 2.5}, {0.3, 0.9}}) {
        Arrays X(nvec, n, context.ctx, random), Y(nvec, n, context.ctx, random),
            Z(nvec, n, context.ctx, random);
        auto xs = Arrays::raw(X.stock), ys = Arrays::raw(Y.stock), zs = Arrays::raw(Z.stock);
        auto xf = Arrays::raw(X.stock_fused), yf = Arrays::raw(Y.stock_fused),
             zf = Arrays::raw(Z.stock_fused);
        auto xq = Arrays::raw(X.fast), yq = Arrays::raw(Y.fast), zq = Arrays::raw(Z.fast);
        ASSERT_EQ(N_VLinearSumVectorArray(nvec, a, xs.data(), b, ys.data(), zs.data()), 0);
        ASSERT_EQ(N_VLinearSumVectorArray(nvec, a, xf.data(), b, yf.data(), zf.data()), 0);
        ASSERT_EQ(N_VLinearSumVectorArray(nvec, a, xq.data(), b, yq.data(), zq.data()), 0);
        for (int i = 0; i < nvec; ++i) {
          expect_array_results(Z.stock[i], Z.stock_fused[i], Z.fast[i], 6.0e3, 2);
        }
        ASSERT_EQ(N_VScaleVectorArray(nvec, c.data(), xs.data(), zs.data()), 0);
        ASSERT_EQ(N_VScaleVectorArray(nvec, c.data(), xf.data(), zf.data()), 0);
        ASSERT_EQ(N_VScaleVectorArray(nvec, c.data(), xq.data(), zq.data()), 0);
        for (int i = 0; i < nvec; ++i) {
          expect_array_results(Z.stock[i], Z.stock_fused[i], Z.fast[i], 0.0, 1);
        }
        ASSERT_EQ(N_VConstVectorArray(nvec, -4.5, zs.data()), 0);
        ASSERT_EQ(N_VConstVectorArray(nvec, -4.5, zf.data()), 0);
        ASSERT_EQ(N_VConstVectorArray(nvec, -4.5, zq.data()), 0);
        for (int i = 0; i < nvec; ++i) {
          expect_array_results(Z.stock[i], Z.stock_fused[i], Z.fast[i], 0.0, 1);
        }
      }
      // Norms: W positive weights, id a mask.
      {
        Arrays X(nvec, n, context.ctx, random), W(nvec, n, context.ctx, random),
            id(1, n, context.ctx, random);
        for (auto* group : {&W.stock, &W.fast}) {
          for (auto& w : *group) {
            for (sunindextype j = 0; j < n; ++j) w.data()[j] = std::fabs(w.data()[j]) + 1e-3;
          }
        }
        auto xs = Arrays::raw(X.stock), ws = Arrays::raw(W.stock);
        auto xq = Arrays::raw(X.fast), wq = Arrays::raw(W.fast);
        std::vector<double> ns(c.size()), nq(c.size());
        ASSERT_EQ(N_VWrmsNormVectorArray(nvec, xs.data(), ws.data(), ns.data()), 0);
        ASSERT_EQ(N_VWrmsNormVectorArray(nvec, xq.data(), wq.data(), nq.data()), 0);
        for (std::size_t i = 0; i < ns.size(); ++i) {
          expect_close_reduction(ns[i], nq[i], std::fabs(ns[i]), n);
        }
        ASSERT_EQ(N_VWrmsNormMaskVectorArray(nvec, xs.data(), ws.data(), id.stock[0].v, ns.data()),
                  0);
        ASSERT_EQ(N_VWrmsNormMaskVectorArray(nvec, xq.data(), wq.data(), id.fast[0].v, nq.data()),
                  0);
        for (std::size_t i = 0; i < ns.size(); ++i) {
          expect_close_reduction(ns[i], nq[i], std::fabs(ns[i]), n);
        }
      }
      // Z[k][j] = c_k X_j + Y[k][j] and Z_j = Σ_k c_k X[k][j], with nsum = nvec arrays of 3.
      {
        const int nsum = nvec;
        const int width = 3;
        Arrays X(width, n, context.ctx, random);
        std::vector<Arrays> Y, Z, XX;
        for (int k = 0; k < nsum; ++k) {
          Y.emplace_back(width, n, context.ctx, random);
          Z.emplace_back(width, n, context.ctx, random);
          XX.emplace_back(width, n, context.ctx, random);
        }
        const auto table = [&](std::vector<Arrays>& a, int which) {
          std::vector<std::vector<N_Vector>> rows;
          for (auto& arr : a) {
            rows.push_back(Arrays::raw(which == 0   ? arr.stock
                                       : which == 1 ? arr.stock_fused
                                                    : arr.fast));
          }
          return rows;
        };
        for (int which = 0; which < 3; ++which) {
          auto xr = Arrays::raw(which == 0 ? X.stock : which == 1 ? X.stock_fused : X.fast);
          auto yr = table(Y, which), zr = table(Z, which);
          std::vector<N_Vector*> yp, zp;
          for (auto& r : yr) yp.push_back(r.data());
          for (auto& r : zr) zp.push_back(r.data());
          ASSERT_EQ(
              N_VScaleAddMultiVectorArray(width, nsum, c.data(), xr.data(), yp.data(), zp.data()),
              0);
        }
        for (int k = 0; k < nsum; ++k) {
          for (int j = 0; j < width; ++j) {
            expect_array_results(
                Z[static_cast<std::size_t>(k)].stock[static_cast<std::size_t>(j)],
                Z[static_cast<std::size_t>(k)].stock_fused[static_cast<std::size_t>(j)],
                Z[static_cast<std::size_t>(k)].fast[static_cast<std::size_t>(j)], 3.0e3, 2);
          }
        }
        Arrays out(width, n, context.ctx, random);
        for (int which = 0; which < 3; ++which) {
          auto xr = table(XX, which);
          std::vector<N_Vector*> xp;
          for (auto& r : xr) xp.push_back(r.data());
          auto zr = Arrays::raw(which == 0 ? out.stock : which == 1 ? out.stock_fused : out.fast);
          ASSERT_EQ(N_VLinearCombinationVectorArray(width, nsum, c.data(), xp.data(), zr.data()),
                    0);
        }
        for (int j = 0; j < width; ++j) {
          expect_array_results(out.stock[static_cast<std::size_t>(j)],
                               out.stock_fused[static_cast<std::size_t>(j)],
                               out.fast[static_cast<std::size_t>(j)], 3.0e3 * nsum, nsum);
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// The dense LU solver.

/// Column-major n×n values: random, made diagonally dominant when `dominant`.
std::vector<double> random_matrix(sunindextype n, Random& random, bool dominant) {
  std::vector<double> a(static_cast<std::size_t>(n * n));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& v : a) v = u(random.engine());
  if (dominant) {
    for (sunindextype i = 0; i < n; ++i)
      a[static_cast<std::size_t>(i * n + i)] += 2.0 * static_cast<double>(n);
  }
  return a;
}

struct Matrix {
  SUNMatrix m = nullptr;
  Matrix(sunindextype n, SUNContext ctx) : m(SUNDenseMatrix(n, n, ctx)) {}
  ~Matrix() { SUNMatDestroy(m); }
  Matrix(const Matrix&) = delete;
  Matrix& operator=(const Matrix&) = delete;
  void set(const std::vector<double>& column_major) {
    const sunindextype n = SM_ROWS_D(m);
    for (sunindextype j = 0; j < n; ++j) {
      for (sunindextype i = 0; i < n; ++i) {
        SM_ELEMENT_D(m, i, j) = column_major[static_cast<std::size_t>(j * n + i)];
      }
    }
  }
};

struct Solver {
  SUNLinearSolver s = nullptr;
  explicit Solver(SUNLinearSolver solver) : s(solver) {}
  ~Solver() {
    if (s != nullptr) SUNLinSolFree(s);
  }
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;
};

/// Solves with airsusp's solver and with SUNLinSol_Dense; both must agree bit for bit and
/// with Eigen's partial-pivoting LU within n·ε·‖A‖‖x‖-ish.
void check_solve(const std::vector<double>& a, sunindextype n, SUNContext ctx, Random& random) {
  Matrix ours(n, ctx), stock(n, ctx);
  ours.set(a);
  stock.set(a);
  Pair x(n, ctx), b(n, ctx);
  b.set(random.values(n));
  Solver fast(airsusp::sim::new_dense_lu_solver(x.fast.v, ours.m, ctx));
  Solver dense(SUNLinSol_Dense(x.stock.v, stock.m, ctx));
  ASSERT_NE(fast.s, nullptr);
  ASSERT_EQ(SUNLinSolInitialize(fast.s), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolInitialize(dense.s), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(fast.s, ours.m), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(dense.s, stock.m), SUNLS_SUCCESS);
  EXPECT_TRUE(same_bits(SM_DATA_D(ours.m), SM_DATA_D(stock.m), n * n)) << "factors, n " << n;
  ASSERT_EQ(SUNLinSolSolve(fast.s, ours.m, x.fast.v, b.fast.v, 0.0), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(dense.s, stock.m, x.stock.v, b.stock.v, 0.0), SUNLS_SUCCESS);
  EXPECT_TRUE(same_bits(x)) << "solution, n " << n;

  const Eigen::Map<const Eigen::MatrixXd> A(a.data(), n, n);
  const Eigen::Map<const Eigen::VectorXd> rhs(b.fast.data(), n);
  const Eigen::VectorXd expected = A.partialPivLu().solve(rhs);
  const Eigen::Map<const Eigen::VectorXd> got(x.fast.data(), n);
  const double cond = A.norm() * A.inverse().norm();
  EXPECT_LE((got - expected).norm(), 10.0 * static_cast<double>(n) * kEps * cond * expected.norm())
      << "n " << n << " cond " << cond;
  // Solving in place (x = b) gives the same.
  ASSERT_EQ(SUNLinSolSolve(fast.s, ours.m, b.fast.v, b.fast.v, 0.0), SUNLS_SUCCESS);
  EXPECT_TRUE(same_bits(b.fast.data(), x.fast.data(), n));
}

TEST_F(FastNVector, DenseLuSolvesWellConditionedSystems) {
  for (sunindextype n : {1, 2, 3, 4, 6, 8, 12, 30}) {
    for (int trial = 0; trial < 5; ++trial) {
      check_solve(random_matrix(n, random, true), n, context.ctx, random);
    }
  }
}

TEST_F(FastNVector, DenseLuPivotsWhereTheDiagonalIsZeroOrSmall) {
  for (sunindextype n : {2, 3, 4, 6, 8}) {
    for (int trial = 0; trial < 5; ++trial) {
      // A permuted, diagonally dominant matrix: its own diagonal is small or zero.
      auto a = random_matrix(n, random, true);
      std::vector<double> shuffled(a.size());
      for (sunindextype j = 0; j < n; ++j) {
        for (sunindextype i = 0; i < n; ++i) {
          shuffled[static_cast<std::size_t>(j * n + (i + 1) % n)] =
              a[static_cast<std::size_t>(j * n + i)];
        }
      }
      for (sunindextype i = 0; i < n; ++i) shuffled[static_cast<std::size_t>(i * n + i)] = 0.0;
      check_solve(shuffled, n, context.ctx, random);
      check_solve(random_matrix(n, random, false), n, context.ctx, random);  // unstructured
    }
  }
}

TEST_F(FastNVector, DenseLuReportsASingularMatrixAsSundialsDoes) {
  const sunindextype n = 4;
  auto a = random_matrix(n, random, true);
  for (sunindextype i = 0; i < n; ++i) a[static_cast<std::size_t>(2 * n + i)] = 0.0;  // column 2
  Matrix ours(n, context.ctx), stock(n, context.ctx);
  ours.set(a);
  stock.set(a);
  Pair y(n, context.ctx);
  Solver fast(airsusp::sim::new_dense_lu_solver(y.fast.v, ours.m, context.ctx));
  Solver dense(SUNLinSol_Dense(y.stock.v, stock.m, context.ctx));
  EXPECT_EQ(SUNLinSolSetup(fast.s, ours.m), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolSetup(dense.s, stock.m), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(fast.s), 3);
  EXPECT_EQ(SUNLinSolLastFlag(fast.s), SUNLinSolLastFlag(dense.s));
}

/// The bytes of a dense matrix's data (entries compared bit for bit).
std::vector<unsigned char> bytes_of(SUNMatrix A) {
  const auto* data = reinterpret_cast<const unsigned char*>(SM_DATA_D(A));
  return {data, data + sizeof(sunrealtype) * static_cast<std::size_t>(SM_LDATA_D(A))};
}

TEST_F(FastNVector, DenseMatrixOperationsAreBitForBitTheStockOnes) {
  for (sunindextype n = 1; n <= 8; ++n) {
    const std::vector<double> values = random_matrix(n, random, false);
    Matrix ours(n, context.ctx), stock(n, context.ctx);
    airsusp::sim::install_fast_dense_matrix_ops(ours.m);
    ASSERT_NE(ours.m->ops->scaleaddi, stock.m->ops->scaleaddi);
    for (double c : {-1.0, 1.0, 0.0, -3.7e-4, 12.5}) {
      ours.set(values);
      stock.set(values);
      ASSERT_EQ(SUNMatScaleAddI(c, ours.m), SUNMAT_SUCCESS);
      ASSERT_EQ(SUNMatScaleAddI(c, stock.m), SUNMAT_SUCCESS);
      EXPECT_EQ(bytes_of(ours.m), bytes_of(stock.m)) << "n " << n << ", c " << c;
    }
    // Copy into a matrix of ours and a stock one, from a matrix with other values.
    Matrix source(n, context.ctx), ours_to(n, context.ctx), stock_to(n, context.ctx);
    airsusp::sim::install_fast_dense_matrix_ops(ours_to.m);
    source.set(values);
    ours_to.set(random_matrix(n, random, true));
    stock_to.set(random_matrix(n, random, true));
    ASSERT_EQ(SUNMatCopy(source.m, ours_to.m), SUNMAT_SUCCESS);
    ASSERT_EQ(SUNMatCopy(source.m, stock_to.m), SUNMAT_SUCCESS);
    EXPECT_EQ(bytes_of(ours_to.m), bytes_of(source.m));
    EXPECT_EQ(bytes_of(stock_to.m), bytes_of(source.m));
    ASSERT_EQ(SUNMatZero(ours_to.m), SUNMAT_SUCCESS);
    ASSERT_EQ(SUNMatZero(stock_to.m), SUNMAT_SUCCESS);
    EXPECT_EQ(bytes_of(ours_to.m), bytes_of(stock_to.m));
    // A clone (CVODE's saved Jacobian) has the same shape and the same operations.
    SUNMatrix clone = SUNMatClone(ours.m);
    ASSERT_NE(clone, nullptr);
    EXPECT_EQ(SUNMatGetID(clone), SUNMATRIX_DENSE);
    EXPECT_EQ(SM_ROWS_D(clone), n);
    EXPECT_EQ(SM_COLUMNS_D(clone), n);
    EXPECT_EQ(clone->ops->scaleaddi, ours.m->ops->scaleaddi);
    EXPECT_EQ(clone->ops->copy, ours.m->ops->copy);
    EXPECT_EQ(clone->ops->zero, ours.m->ops->zero);
    EXPECT_EQ(clone->ops->clone, ours.m->ops->clone);
    SUNMatDestroy(clone);
  }
  // Copies between different shapes are refused, as by the stock operation.
  Matrix three(3, context.ctx), four(4, context.ctx);
  airsusp::sim::install_fast_dense_matrix_ops(four.m);
  EXPECT_EQ(SUNMatCopy(three.m, four.m), SUNMAT_ILL_INPUT);
  // Rectangular: the identity added on the leading diagonal, as the stock one does.
  SUNMatrix wide_ours = SUNDenseMatrix(3, 5, context.ctx);
  SUNMatrix wide_stock = SUNDenseMatrix(3, 5, context.ctx);
  airsusp::sim::install_fast_dense_matrix_ops(wide_ours);
  for (sunindextype k = 0; k < 15; ++k) {
    SM_DATA_D(wide_ours)[k] = SM_DATA_D(wide_stock)[k] = 0.1 * static_cast<double>(k);
  }
  SUNMatScaleAddI(-2.0, wide_ours);
  SUNMatScaleAddI(-2.0, wide_stock);
  EXPECT_EQ(bytes_of(wide_ours), bytes_of(wide_stock));
  SUNMatDestroy(wide_ours);
  SUNMatDestroy(wide_stock);
}

TEST_F(FastNVector, DenseLuDescribesItselfAndRefusesWrongShapes) {
  Pair y(5, context.ctx);
  Matrix a(5, context.ctx);
  Solver s(airsusp::sim::new_dense_lu_solver(y.fast.v, a.m, context.ctx));
  ASSERT_NE(s.s, nullptr);
  EXPECT_EQ(SUNLinSolGetType(s.s), SUNLINEARSOLVER_DIRECT);
  EXPECT_EQ(SUNLinSolGetID(s.s), SUNLINEARSOLVER_CUSTOM);
  long real_words = -1, integer_words = -1;
  EXPECT_EQ(SUNLinSolSpace(s.s, &real_words, &integer_words), SUNLS_SUCCESS);
  EXPECT_EQ(real_words, 0);
  EXPECT_EQ(integer_words, 7);
  Matrix other(4, context.ctx);
  EXPECT_EQ(SUNLinSolSetup(s.s, other.m), SUNLS_ILL_INPUT);
  EXPECT_EQ(airsusp::sim::new_dense_lu_solver(y.fast.v, other.m, context.ctx), nullptr);
  SUNMatrix rectangular = SUNDenseMatrix(5, 4, context.ctx);
  EXPECT_EQ(airsusp::sim::new_dense_lu_solver(y.fast.v, rectangular, context.ctx), nullptr);
  SUNMatDestroy(rectangular);
}

// ---------------------------------------------------------------------------------------
// CVODE end to end.

/// Robertson's chemical kinetics (stiff, 3 states) with a root where y1 falls to 0.5.
int robertson(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* /*data*/) {
  const double* v = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  d[0] = -0.04 * v[0] + 1.0e4 * v[1] * v[2];
  d[2] = 3.0e7 * v[1] * v[1];
  d[1] = -d[0] - d[2];
  return 0;
}

int robertson_root(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* /*data*/) {
  g[0] = N_VGetArrayPointer(y)[0] - 0.5;
  return 0;
}

struct CvodeRun {
  std::vector<double> samples;  // t, y at each return
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0;
};

CvodeRun run_robertson(bool fast_kernels) {
  Context context;
  const sunindextype n = 3;
  N_Vector y = fast_kernels ? airsusp::sim::new_fast_serial_vector(n, context.ctx)
                            : N_VNew_Serial(n, context.ctx);
  N_Vector abs_tol = N_VClone(y);
  NV_Ith_S(y, 0) = 1.0;
  NV_Ith_S(y, 1) = 0.0;
  NV_Ith_S(y, 2) = 0.0;
  NV_Ith_S(abs_tol, 0) = 1e-8;
  NV_Ith_S(abs_tol, 1) = 1e-14;
  NV_Ith_S(abs_tol, 2) = 1e-6;
  SUNMatrix a = SUNDenseMatrix(n, n, context.ctx);
  SUNLinearSolver ls = fast_kernels ? airsusp::sim::new_dense_lu_solver(y, a, context.ctx)
                                    : SUNLinSol_Dense(y, a, context.ctx);
  void* memory = CVodeCreate(CV_BDF, context.ctx);
  EXPECT_EQ(CVodeInit(memory, robertson, 0.0, y), CV_SUCCESS);
  EXPECT_EQ(CVodeSVtolerances(memory, 1e-6, abs_tol), CV_SUCCESS);
  EXPECT_EQ(CVodeSetLinearSolver(memory, ls, a), CVLS_SUCCESS);
  EXPECT_EQ(CVodeRootInit(memory, 1, robertson_root), CV_SUCCESS);
  EXPECT_EQ(CVodeSetMaxNumSteps(memory, 20000), CV_SUCCESS);
  CvodeRun run;
  double t_out = 0.4;
  for (int k = 0; k < 10; ++k) {
    double t = 0.0;
    const int flag = CVode(memory, t_out, y, &t, CV_NORMAL);
    EXPECT_GE(flag, 0);
    run.samples.push_back(t);
    for (sunindextype i = 0; i < n; ++i) run.samples.push_back(NV_Ith_S(y, i));
    if (flag == CV_SUCCESS) t_out *= 10.0;
  }
  CVodeGetNumSteps(memory, &run.steps);
  CVodeGetNumRhsEvals(memory, &run.rhs_evaluations);
  CVodeGetNumJacEvals(memory, &run.jacobian_evaluations);
  CVodeFree(&memory);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(abs_tol);
  N_VDestroy(y);
  return run;
}

TEST(FastNVectorCvode, RobertsonRunIsBitForBitTheStockOne) {
  const CvodeRun stock = run_robertson(false);
  const CvodeRun fast = run_robertson(true);
  EXPECT_GT(stock.steps, 100);
  EXPECT_GT(stock.jacobian_evaluations, 5);
  EXPECT_EQ(fast.steps, stock.steps);
  EXPECT_EQ(fast.rhs_evaluations, stock.rhs_evaluations);
  EXPECT_EQ(fast.jacobian_evaluations, stock.jacobian_evaluations);
  ASSERT_EQ(fast.samples.size(), stock.samples.size());
  EXPECT_TRUE(same_bits(fast.samples.data(), stock.samples.data(),
                        static_cast<sunindextype>(stock.samples.size())));
}

}  // namespace
}  // namespace airsusp
