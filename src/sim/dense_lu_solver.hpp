#pragma once
/// A SUNDIALS direct linear solver for the small dense Newton systems of CVODE, compiled
/// with airsusp (Debian's SUNDIALS libraries are built without optimisation).
///
/// CVODE's Newton iteration solves M δ = b with M = I − γ J, J = ∂f/∂y. The matrix is
/// SUNDIALS' own dense SUNMatrix (column-major, `SM_ELEMENT_D(A, i, j)`), unchanged, so
/// the difference-quotient Jacobian and an analytic Jacobian write into it as before.
/// `setup` factors M in place as P M = L U (Gaussian elimination with partial pivoting:
/// in column k the pivot is the first row of largest |m_ik|; L has a unit diagonal and
/// its multipliers are m_ik · (1 / u_kk)); `solve` copies b into x and does the
/// permutation and the two triangular solves. The floating-point operations and their
/// order are those of SUNDIALS' dense solver (SUNLinSol_Dense), so the solutions are bit
/// for bit the same and a run's trajectory does not change. For n ≤ 8 the loops are
/// instantiated at the fixed size and unrolled. `install_fast_dense_matrix_ops` does the
/// same for the dense matrix's zero, copy, scale-add-identity and clone.
///
/// Header-only so that it needs no entry in src/CMakeLists.txt.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstddef>
#include <new>
#include <vector>

namespace airsusp::sim {

namespace dense_lu_detail {

/// Factors the n×n column-major matrix with columns `cols[j]` in place as P A = L U and
/// records the row interchanges in `pivots` (row k was swapped with row pivots[k]).
/// Returns 0, or k + 1 when column k has no nonzero pivot (A singular; the factors are
/// then incomplete). kSize > 0 fixes n at compile time (the loops unroll), 0 takes `n`.
template <sunindextype kSize>
sunindextype lu_factor_sized(sunindextype n_runtime, sunrealtype* const* cols,
                             sunindextype* pivots) {
  const sunindextype n = kSize > 0 ? kSize : n_runtime;
  for (sunindextype k = 0; k < n; ++k) {
    sunrealtype* col_k = cols[k];
    sunindextype pivot_row = k;
    for (sunindextype i = k + 1; i < n; ++i) {
      if (std::fabs(col_k[i]) > std::fabs(col_k[pivot_row])) pivot_row = i;
    }
    pivots[k] = pivot_row;
    if (col_k[pivot_row] == 0.0) return k + 1;
    if (pivot_row != k) {
      for (sunindextype j = 0; j < n; ++j) {
        const sunrealtype swap = cols[j][pivot_row];
        cols[j][pivot_row] = cols[j][k];
        cols[j][k] = swap;
      }
    }
    const sunrealtype inverse_pivot = 1.0 / col_k[k];
    for (sunindextype i = k + 1; i < n; ++i) col_k[i] *= inverse_pivot;
    for (sunindextype j = k + 1; j < n; ++j) {
      sunrealtype* col_j = cols[j];
      const sunrealtype u_kj = col_j[k];
      if (u_kj == 0.0) continue;
#pragma GCC unroll 8
      for (sunindextype i = k + 1; i < n; ++i) col_j[i] -= u_kj * col_k[i];
    }
  }
  return 0;
}

/// Solves A x = b in place (`b` becomes x) with the factors of `lu_factor_sized`.
template <sunindextype kSize>
void lu_solve_sized(sunindextype n_runtime, const sunrealtype* const* cols,
                    const sunindextype* pivots, sunrealtype* b) {
  const sunindextype n = kSize > 0 ? kSize : n_runtime;
  if (n < 1) return;
  for (sunindextype k = 0; k < n; ++k) {
    const sunindextype p = pivots[k];
    if (p != k) {
      const sunrealtype swap = b[k];
      b[k] = b[p];
      b[p] = swap;
    }
  }
  for (sunindextype k = 0; k + 1 < n; ++k) {  // L y = P b, L unit lower triangular
    const sunrealtype* col_k = cols[k];
    const sunrealtype b_k = b[k];
#pragma GCC unroll 8
    for (sunindextype i = k + 1; i < n; ++i) b[i] -= col_k[i] * b_k;
  }
  for (sunindextype k = n - 1; k > 0; --k) {  // U x = y
    const sunrealtype* col_k = cols[k];
    b[k] /= col_k[k];
    const sunrealtype b_k = b[k];
#pragma GCC unroll 8
    for (sunindextype i = 0; i < k; ++i) b[i] -= col_k[i] * b_k;
  }
  b[0] /= cols[0][0];
}

/// Calls `f.template operator()<N>()` with N = n for 1 ≤ n ≤ 8 (the sizes of our systems,
/// unrolled), else N = 0 (the loops run to n).
template <typename F>
decltype(auto) with_size(sunindextype n, F&& f) {
  switch (n) {
    case 1:
      return f.template operator()<1>();
    case 2:
      return f.template operator()<2>();
    case 3:
      return f.template operator()<3>();
    case 4:
      return f.template operator()<4>();
    case 5:
      return f.template operator()<5>();
    case 6:
      return f.template operator()<6>();
    case 7:
      return f.template operator()<7>();
    case 8:
      return f.template operator()<8>();
    default:
      return f.template operator()<0>();
  }
}

inline sunindextype lu_factor(sunindextype n, sunrealtype* const* cols, sunindextype* pivots) {
  return with_size(n,
                   [&]<sunindextype kSize>() { return lu_factor_sized<kSize>(n, cols, pivots); });
}

inline void lu_solve(sunindextype n, const sunrealtype* const* cols, const sunindextype* pivots,
                     sunrealtype* b) {
  with_size(n, [&]<sunindextype kSize>() { lu_solve_sized<kSize>(n, cols, pivots, b); });
}

struct Content {
  sunindextype size = 0;
  std::vector<sunindextype> pivots;
  sunindextype last_flag = 0;
  bool serial = false;  ///< vectors are serial: read their data without the generic call
};

inline sunrealtype* array_of(const Content& c, N_Vector v) {
  return c.serial ? NV_DATA_S(v) : N_VGetArrayPointer(v);
}

inline Content* content(SUNLinearSolver solver) { return static_cast<Content*>(solver->content); }

inline SUNLinearSolver_Type get_type(SUNLinearSolver /*solver*/) { return SUNLINEARSOLVER_DIRECT; }

inline SUNLinearSolver_ID get_id(SUNLinearSolver /*solver*/) { return SUNLINEARSOLVER_CUSTOM; }

inline int initialize(SUNLinearSolver solver) {
  content(solver)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

/// Factors A in place. SUNLS_LUFACT_FAIL (recoverable: CVODE retries) for a singular A,
/// SUNLS_ILL_INPUT for a matrix that is not dense n×n.
inline int setup(SUNLinearSolver solver, SUNMatrix A) {
  Content* c = content(solver);
  if (A == nullptr || SUNMatGetID(A) != SUNMATRIX_DENSE || SM_ROWS_D(A) != c->size ||
      SM_COLUMNS_D(A) != c->size) {
    c->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  c->last_flag = lu_factor(c->size, SM_COLS_D(A), c->pivots.data());
  return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

/// x = A⁻¹ b with the factors of the last `setup`; `tol` is not used (direct solver).
inline int solve(SUNLinearSolver solver, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype /*tol*/) {
  Content* c = content(solver);
  if (A == nullptr || x == nullptr || b == nullptr) {
    c->last_flag = SUNLS_MEM_NULL;
    return SUNLS_MEM_NULL;
  }
  sunrealtype* xd = array_of(*c, x);
  const sunrealtype* bd = array_of(*c, b);
  if (xd != bd) {
    for (sunindextype i = 0; i < c->size; ++i) xd[i] = bd[i];
  }
  lu_solve(c->size, SM_COLS_D(A), c->pivots.data(), xd);
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

inline sunindextype last_flag(SUNLinearSolver solver) { return content(solver)->last_flag; }

/// Work space: no reals, the pivots and two integers.
inline int space(SUNLinearSolver solver, long int* real_words, long int* integer_words) {
  *real_words = 0;
  *integer_words = 2 + static_cast<long int>(content(solver)->size);
  return SUNLS_SUCCESS;
}

inline int free_solver(SUNLinearSolver solver) {
  if (solver == nullptr) return SUNLS_SUCCESS;
  delete content(solver);
  solver->content = nullptr;
  SUNLinSolFreeEmpty(solver);
  return SUNLS_SUCCESS;
}

/// The dense matrix operations CVODE's linear-solver interface calls at every setup of the
/// Newton matrix (zero, copy of the saved Jacobian, M = c A + I) and clone (for the saved
/// Jacobian), in the stock SUNMatrix_Dense's arithmetic and order: zero writes 0.0,
/// copy copies, scaleaddi multiplies every entry by c and then adds 1 on the diagonal.
namespace dense_matrix_detail {

inline bool same_shape(SUNMatrix A, SUNMatrix B) {
  return SUNMatGetID(A) == SUNMATRIX_DENSE && SUNMatGetID(B) == SUNMATRIX_DENSE &&
         SM_ROWS_D(A) == SM_ROWS_D(B) && SM_COLUMNS_D(A) == SM_COLUMNS_D(B);
}

inline int zero(SUNMatrix A) {
  sunrealtype* data = SM_DATA_D(A);
  const sunindextype length = SM_LDATA_D(A);
  for (sunindextype i = 0; i < length; ++i) data[i] = 0.0;
  return SUNMAT_SUCCESS;
}

inline int copy(SUNMatrix A, SUNMatrix B) {
  if (!same_shape(A, B)) return SUNMAT_ILL_INPUT;
  const sunrealtype* from = SM_DATA_D(A);
  sunrealtype* to = SM_DATA_D(B);
  const sunindextype length = SM_ROWS_D(A) * SM_COLUMNS_D(A);
  for (sunindextype i = 0; i < length; ++i) to[i] = from[i];
  return SUNMAT_SUCCESS;
}

inline int scale_add_identity(sunrealtype c, SUNMatrix A) {
  const sunindextype rows = SM_ROWS_D(A);
  const sunindextype columns = SM_COLUMNS_D(A);
  for (sunindextype j = 0; j < columns; ++j) {
    sunrealtype* column = SM_COLUMN_D(A, j);
    for (sunindextype i = 0; i < rows; ++i) column[i] *= c;
    if (j < rows) column[j] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

inline SUNMatrix clone(SUNMatrix A);

inline void install(SUNMatrix A) {
  A->ops->zero = zero;
  A->ops->copy = copy;
  A->ops->scaleaddi = scale_add_identity;
  A->ops->clone = clone;
}

inline SUNMatrix clone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
  if (B != nullptr) install(B);
  return B;
}

}  // namespace dense_matrix_detail

}  // namespace dense_lu_detail

/// Points the operation table of the dense SUNMatrix `A` at zero, copy, scale-add-identity
/// and clone compiled with airsusp (dense_matrix_detail above; clones get them too), the
/// rest stays SUNDIALS'. Returns `A`; a null or non-dense matrix is returned unchanged.
inline SUNMatrix install_fast_dense_matrix_ops(SUNMatrix A) {
  if (A == nullptr || A->ops == nullptr || SUNMatGetID(A) != SUNMATRIX_DENSE) return A;
  dense_lu_detail::dense_matrix_detail::install(A);
  return A;
}

/// New direct linear solver for the square dense SUNMatrix `A` (`SUNDenseMatrix(n, n)`)
/// and vectors like `y` (serial: N_VGetArrayPointer must give the data). Type
/// SUNLINEARSOLVER_DIRECT, ID SUNLINEARSOLVER_CUSTOM; pass it with `A` to
/// `CVodeSetLinearSolver`. Returns nullptr for an A that is not square dense, a `y` of
/// another length or without array access, or no memory. Free with `SUNLinSolFree`.
inline SUNLinearSolver new_dense_lu_solver(N_Vector y, SUNMatrix A, SUNContext context) {
  if (y == nullptr || A == nullptr || SUNMatGetID(A) != SUNMATRIX_DENSE) return nullptr;
  const sunindextype n = SM_ROWS_D(A);
  if (SM_COLUMNS_D(A) != n || N_VGetLength(y) != n || N_VGetArrayPointer(y) == nullptr) {
    return nullptr;
  }
  SUNLinearSolver solver = SUNLinSolNewEmpty(context);
  if (solver == nullptr) return nullptr;
  auto* c = new (std::nothrow) dense_lu_detail::Content;
  if (c == nullptr) {
    SUNLinSolFreeEmpty(solver);
    return nullptr;
  }
  c->size = n;
  c->serial = N_VGetVectorID(y) == SUNDIALS_NVEC_SERIAL;
  try {
    c->pivots.assign(static_cast<std::size_t>(n), 0);
  } catch (const std::bad_alloc&) {
    delete c;
    SUNLinSolFreeEmpty(solver);
    return nullptr;
  }
  solver->content = c;
  namespace d = dense_lu_detail;
  solver->ops->gettype = d::get_type;
  solver->ops->getid = d::get_id;
  solver->ops->initialize = d::initialize;
  solver->ops->setup = d::setup;
  solver->ops->solve = d::solve;
  solver->ops->lastflag = d::last_flag;
  solver->ops->space = d::space;
  solver->ops->free = d::free_solver;
  return solver;
}

}  // namespace airsusp::sim
