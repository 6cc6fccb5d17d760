#pragma once
/// A SUNDIALS serial N_Vector whose operations are compiled with airsusp.
///
/// Debian's SUNDIALS 6.4.1 libraries are built without optimisation, and for our small
/// systems (4 to 8 states) CVODE spends a third of its time in the serial vector kernels.
/// The generic N_Vector dispatches every operation through the table `v->ops` (public in
/// `sundials/sundials_nvector.h`), which `N_VClone` and `N_VCloneEmpty` copy to every
/// vector CVODE makes from ours. `install_fast_serial_ops` points that table at the
/// kernels below; the vector stays a serial vector (same content, same ID, same array
/// access), so everything that reads `NV_DATA_S` or `N_VGetArrayPointer` still works.
///
/// Arithmetic: each kernel does, element by element, the same floating-point operations
/// in the same order as the stock serial kernel or, for the fused and vector-array
/// operations that the stock vector leaves unset, as the generic fallback CVODE uses then
/// (a sequence of `N_VScale` and `N_VLinearSum`). So results are bit for bit those of
/// the stock vector and a run's trajectory does not change; reductions sum in index order.
/// In particular `linear_sum` keeps the stock factorisations a(x + y) when a = b and
/// a(x − y) when a = −b (a, b ≠ ±1); every other case is a·x + b·y.
///
/// Header-only so that it needs no entry in src/CMakeLists.txt; the kernels are
/// `inline`, so each has one address in the program.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_nvector.h>
#include <sundials/sundials_types.h>

#include <cmath>

namespace airsusp::sim {

namespace fast_nvector_detail {

inline sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }
inline sunrealtype* data(N_Vector v) { return NV_DATA_S(v); }

/// z = a x + b y, with the stock serial kernel's rounding (see the file comment).
inline void linear_sum_arrays(sunindextype n, sunrealtype a, const sunrealtype* x, sunrealtype b,
                              const sunrealtype* y, sunrealtype* z) {
  // a = ±b: a is ±1 exactly when b is, and then the stock kernel adds or subtracts.
  if ((a == b || a == -b) && a != 1.0 && a != -1.0) {
    if (a == b) {
      for (sunindextype i = 0; i < n; ++i) z[i] = a * (x[i] + y[i]);
    } else {
      for (sunindextype i = 0; i < n; ++i) z[i] = a * (x[i] - y[i]);
    }
    return;
  }
  for (sunindextype i = 0; i < n; ++i) z[i] = a * x[i] + b * y[i];
}

/// Σ (x_i w_i)² in index order, over the i with id_i > 0 when `id` is given.
inline sunrealtype weighted_square_sum(sunindextype n, const sunrealtype* x, const sunrealtype* w,
                                       const sunrealtype* id) {
  sunrealtype sum = 0.0;
  if (id == nullptr) {
    for (sunindextype i = 0; i < n; ++i) {
      const sunrealtype p = x[i] * w[i];
      sum += p * p;
    }
  } else {
    for (sunindextype i = 0; i < n; ++i) {
      if (id[i] > 0.0) {
        const sunrealtype p = x[i] * w[i];
        sum += p * p;
      }
    }
  }
  return sum;
}

/// √s, and 0 for s ≤ 0 (SUNRsqrt).
inline sunrealtype root_or_zero(sunrealtype s) { return s <= 0.0 ? 0.0 : std::sqrt(s); }

// Standard operations (the N_V* functions of sundials_nvector.h, without "N_V").

inline void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  linear_sum_arrays(length(x), a, data(x), b, data(y), data(z));
}

inline void constant(sunrealtype c, N_Vector z) {
  const sunindextype n = length(z);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

inline void product(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  const sunrealtype* yd = data(y);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

inline void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  const sunrealtype* yd = data(y);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

inline void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

inline void absolute(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

inline void inverse(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

inline void add_const(N_Vector x, sunrealtype b, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

inline sunrealtype dot_prod(N_Vector x, N_Vector y) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  const sunrealtype* yd = data(y);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

/// max |x_i|; 0 for an empty vector; NaN components are skipped.
inline sunrealtype max_norm(N_Vector x) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype largest = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    if (std::fabs(xd[i]) > largest) largest = std::fabs(xd[i]);
  }
  return largest;
}

inline sunrealtype wsqr_sum(N_Vector x, N_Vector w) {
  return weighted_square_sum(length(x), data(x), data(w), nullptr);
}

inline sunrealtype wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
  return weighted_square_sum(length(x), data(x), data(w), data(id));
}

/// √(Σ (x_i w_i)² / n).
inline sunrealtype wrms_norm(N_Vector x, N_Vector w) {
  return root_or_zero(wsqr_sum(x, w) / static_cast<sunrealtype>(length(x)));
}

/// √(Σ_{id_i > 0} (x_i w_i)² / n).
inline sunrealtype wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return root_or_zero(wsqr_sum_mask(x, w, id) / static_cast<sunrealtype>(length(x)));
}

inline sunrealtype minimum(N_Vector x) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype smallest = xd[0];
  for (sunindextype i = 1; i < n; ++i) {
    if (xd[i] < smallest) smallest = xd[i];
  }
  return smallest;
}

/// √(Σ (x_i w_i)²).
inline sunrealtype wl2_norm(N_Vector x, N_Vector w) { return root_or_zero(wsqr_sum(x, w)); }

inline sunrealtype l1_norm(N_Vector x) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += std::fabs(xd[i]);
  return sum;
}

/// z_i = 1 if |x_i| ≥ c, else 0.
inline void compare(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]) >= c ? 1.0 : 0.0;
}

/// z_i = 1/x_i where x_i ≠ 0 (z_i untouched where x_i = 0); true when no x_i is 0.
inline sunbooleantype inv_test(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  sunbooleantype no_zero = SUNTRUE;
  for (sunindextype i = 0; i < n; ++i) {
    if (xd[i] == 0.0) {
      no_zero = SUNFALSE;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return no_zero;
}

/// Constraint test: c_i = 2 needs x_i > 0, 1 needs x_i ≥ 0, −1 needs x_i ≤ 0, −2 needs
/// x_i < 0, 0 nothing. m_i = 1 where the test fails, else 0; true when none fails.
inline sunbooleantype constr_mask(N_Vector c, N_Vector x, N_Vector m) {
  const sunindextype n = length(x);
  const sunrealtype* cd = data(c);
  const sunrealtype* xd = data(x);
  sunrealtype* md = data(m);
  sunbooleantype all_pass = SUNTRUE;
  for (sunindextype i = 0; i < n; ++i) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    const sunrealtype signed_x = xd[i] * cd[i];
    const bool strict = std::fabs(cd[i]) > 1.5;
    const bool fails = strict ? signed_x <= 0.0 : (std::fabs(cd[i]) > 0.5 && signed_x < 0.0);
    if (fails) {
      md[i] = 1.0;
      all_pass = SUNFALSE;
    }
  }
  return all_pass;
}

/// min over denom_i ≠ 0 of num_i / denom_i; SUN_BIG_REAL when every denom_i is 0.
inline sunrealtype min_quotient(N_Vector num, N_Vector denom) {
  const sunindextype n = length(num);
  const sunrealtype* nd = data(num);
  const sunrealtype* dd = data(denom);
  sunrealtype smallest = SUN_BIG_REAL;
  bool found = false;
  for (sunindextype i = 0; i < n; ++i) {
    if (dd[i] == 0.0) continue;
    const sunrealtype q = nd[i] / dd[i];
    smallest = found ? (smallest < q ? smallest : q) : q;
    found = true;
  }
  return smallest;
}

// Fused operations. Return 0, or −1 for nvec < 1 (as the serial ones do).

/// z = Σ_i c_i X_i. z may be X[0], no other X[i].
inline int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  const sunindextype n = length(z);
  sunrealtype* zd = data(z);
  const sunrealtype* x0 = data(X[0]);
  for (sunindextype j = 0; j < n; ++j) zd[j] = c[0] * x0[j];
  for (int i = 1; i < nvec; ++i) {
    const sunrealtype ci = c[i];
    const sunrealtype* xi = data(X[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] = ci * xi[j] + zd[j];
  }
  return 0;
}

/// Z_i = a_i x + Y_i.
inline int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  const sunindextype n = length(x);
  const sunrealtype* xd = data(x);
  for (int i = 0; i < nvec; ++i) {
    const sunrealtype ai = a[i];
    const sunrealtype* yd = data(Y[i]);
    sunrealtype* zd = data(Z[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] = ai * xd[j] + yd[j];
  }
  return 0;
}

/// d_i = x · Y_i.
inline int dot_prod_multi(int nvec, N_Vector x, N_Vector* Y, sunrealtype* d) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) d[i] = dot_prod(x, Y[i]);
  return 0;
}

// Vector-array operations.

/// Z_i = a X_i + b Y_i.
inline int linear_sum_vector_array(int nvec, sunrealtype a, N_Vector* X, sunrealtype b, N_Vector* Y,
                                   N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) linear_sum(a, X[i], b, Y[i], Z[i]);
  return 0;
}

/// Z_i = c_i X_i.
inline int scale_vector_array(int nvec, sunrealtype* c, N_Vector* X, N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) scale(c[i], X[i], Z[i]);
  return 0;
}

/// Z_i = c.
inline int const_vector_array(int nvec, sunrealtype c, N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) constant(c, Z[i]);
  return 0;
}

inline int wrms_norm_vector_array(int nvec, N_Vector* X, N_Vector* W, sunrealtype* norms) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) norms[i] = wrms_norm(X[i], W[i]);
  return 0;
}

inline int wrms_norm_mask_vector_array(int nvec, N_Vector* X, N_Vector* W, N_Vector id,
                                       sunrealtype* norms) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) norms[i] = wrms_norm_mask(X[i], W[i], id);
  return 0;
}

/// Z[k][j] = a_k X_j + Y[k][j], j < nvec, k < nsum.
inline int scale_add_multi_vector_array(int nvec, int nsum, sunrealtype* a, N_Vector* X,
                                        N_Vector** Y, N_Vector** Z) {
  if (nvec < 1 || nsum < 1) return -1;
  for (int j = 0; j < nvec; ++j) {
    const sunindextype n = length(X[j]);
    const sunrealtype* xd = data(X[j]);
    for (int k = 0; k < nsum; ++k) {
      const sunrealtype ak = a[k];
      const sunrealtype* yd = data(Y[k][j]);
      sunrealtype* zd = data(Z[k][j]);
      for (sunindextype i = 0; i < n; ++i) zd[i] = ak * xd[i] + yd[i];
    }
  }
  return 0;
}

/// Z_j = Σ_k c_k X[k][j], j < nvec. Z may be X[0], no other X[k].
inline int linear_combination_vector_array(int nvec, int nsum, sunrealtype* c, N_Vector** X,
                                           N_Vector* Z) {
  if (nvec < 1 || nsum < 1) return -1;
  for (int j = 0; j < nvec; ++j) {
    const sunindextype n = length(Z[j]);
    sunrealtype* zd = data(Z[j]);
    const sunrealtype* x0 = data(X[0][j]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
    for (int k = 1; k < nsum; ++k) {
      const sunrealtype ck = c[k];
      const sunrealtype* xk = data(X[k][j]);
      for (sunindextype i = 0; i < n; ++i) zd[i] = ck * xk[i] + zd[i];
    }
  }
  return 0;
}

}  // namespace fast_nvector_detail

/// Points the operation table of the serial vector `v` at airsusp's kernels: every
/// standard operation from linearsum to minquotient, the fused and vector-array
/// operations (which the stock vector leaves unset) and the local reductions. Vectors
/// cloned from `v` afterwards share the kernels. Returns `v`; nullptr stays nullptr.
/// Throws nothing; `v` must be a serial vector (`N_VGetVectorID(v) == SUNDIALS_NVEC_SERIAL`).
inline N_Vector install_fast_serial_ops(N_Vector v) {
  if (v == nullptr || v->ops == nullptr) return v;
  namespace k = fast_nvector_detail;
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = k::linear_sum;
  ops->nvconst = k::constant;
  ops->nvprod = k::product;
  ops->nvdiv = k::quotient;
  ops->nvscale = k::scale;
  ops->nvabs = k::absolute;
  ops->nvinv = k::inverse;
  ops->nvaddconst = k::add_const;
  ops->nvdotprod = k::dot_prod;
  ops->nvmaxnorm = k::max_norm;
  ops->nvwrmsnorm = k::wrms_norm;
  ops->nvwrmsnormmask = k::wrms_norm_mask;
  ops->nvmin = k::minimum;
  ops->nvwl2norm = k::wl2_norm;
  ops->nvl1norm = k::l1_norm;
  ops->nvcompare = k::compare;
  ops->nvinvtest = k::inv_test;
  ops->nvconstrmask = k::constr_mask;
  ops->nvminquotient = k::min_quotient;

  ops->nvlinearcombination = k::linear_combination;
  ops->nvscaleaddmulti = k::scale_add_multi;
  ops->nvdotprodmulti = k::dot_prod_multi;

  ops->nvlinearsumvectorarray = k::linear_sum_vector_array;
  ops->nvscalevectorarray = k::scale_vector_array;
  ops->nvconstvectorarray = k::const_vector_array;
  ops->nvwrmsnormvectorarray = k::wrms_norm_vector_array;
  ops->nvwrmsnormmaskvectorarray = k::wrms_norm_mask_vector_array;
  ops->nvscaleaddmultivectorarray = k::scale_add_multi_vector_array;
  ops->nvlinearcombinationvectorarray = k::linear_combination_vector_array;

  ops->nvdotprodlocal = k::dot_prod;
  ops->nvmaxnormlocal = k::max_norm;
  ops->nvminlocal = k::minimum;
  ops->nvl1normlocal = k::l1_norm;
  ops->nvinvtestlocal = k::inv_test;
  ops->nvconstrmasklocal = k::constr_mask;
  ops->nvminquotientlocal = k::min_quotient;
  ops->nvwsqrsumlocal = k::wsqr_sum;
  ops->nvwsqrsummasklocal = k::wsqr_sum_mask;
  if (ops->nvdotprodmultilocal != nullptr) ops->nvdotprodmultilocal = k::dot_prod_multi;
  return v;
}

/// `N_VNew_Serial(length, context)` with airsusp's kernels installed; nullptr when
/// SUNDIALS cannot allocate it. Free with `N_VDestroy`.
inline N_Vector new_fast_serial_vector(sunindextype length, SUNContext context) {
  return install_fast_serial_ops(N_VNew_Serial(length, context));
}

}  // namespace airsusp::sim
