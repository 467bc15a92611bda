#include "wiresculpt/geometry/sparse_solver.h"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <string>
#include <vector>

#include "wiresculpt/core/error.h"

#ifdef WS_USE_CHOLMOD
#include <cholmod.h>
#include <dlfcn.h>

#include <mutex>
#endif

namespace ws {

SolverBackend default_solver_backend() {
#ifdef WS_USE_CHOLMOD
  return SolverBackend::kCholmod;
#else
  return SolverBackend::kEigenLDLT;
#endif
}

const char* solver_backend_name(SolverBackend backend) {
  switch (backend) {
    case SolverBackend::kEigenLDLT:
      return "eigen-ldlt";
    case SolverBackend::kCholmod:
      return "cholmod";
  }
  return "unknown";
}

bool solver_backend_available(SolverBackend backend) {
#ifdef WS_USE_CHOLMOD
  (void)backend;
  return true;
#else
  return backend == SolverBackend::kEigenLDLT;
#endif
}

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A simplicial LDL^T factor, P A P^T = L D L^T with L unit lower triangular (strictly lower
// part stored column major), solved for many right-hand sides in one sweep. Eigen's
// SimplicialLDLT (and CHOLMOD's supernodal solve with the reference BLAS Debian links) handle a
// matrix right-hand side column by column or with slow level-3 kernels; here the right-hand
// sides are stored row major, so every factor entry updates one contiguous row of k values
// (vectorised), and the factor is read from memory once per solve whatever k is.
struct SweepFactor {
  Eigen::Index n = 0;
  const int* perm = nullptr;  // row perm[i] of P b is b[i]; null for the identity
  const int* outer = nullptr;
  const int* inner = nullptr;
  const double* value = nullptr;
  const double* diag = nullptr;

  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const {
    const Eigen::Index k = B.cols();
    RowMajorMatrix Y(n, k);
    for (Eigen::Index i = 0; i < n; ++i) Y.row(perm ? perm[i] : i) = B.row(i);
    double* y = Y.data();
    // L z = P b: scatter each finished row downward.
    for (Eigen::Index j = 0; j < n; ++j) {
      const double* yj = y + j * k;
      for (int p = outer[j]; p < outer[j + 1]; ++p) {
        const Eigen::Index i = inner[p];
        if (i <= j) continue;
        double* yi = y + i * k;
        const double v = value[p];
        for (Eigen::Index c = 0; c < k; ++c) yi[c] -= v * yj[c];
      }
    }
    for (Eigen::Index i = 0; i < n; ++i) Y.row(i) /= diag[i];
    // L^T x = z: gather from the rows below.
    for (Eigen::Index j = n - 1; j >= 0; --j) {
      double* yj = y + j * k;
      for (int p = outer[j]; p < outer[j + 1]; ++p) {
        const Eigen::Index i = inner[p];
        if (i <= j) continue;
        const double* yi = y + i * k;
        const double v = value[p];
        for (Eigen::Index c = 0; c < k; ++c) yj[c] -= v * yi[c];
      }
    }
    Eigen::MatrixXd X(n, k);
    for (Eigen::Index i = 0; i < n; ++i) X.row(i) = Y.row(perm ? perm[i] : i);
    return X;
  }
};

class EigenLdlt {
 public:
  void factor(const SparseMatrix& A) {
    ldlt_.compute(A);
    if (ldlt_.info() != Eigen::Success)
      throw SolverError("sparse factorization failed: matrix is not positive definite");
    diag_ = ldlt_.vectorD();  // vectorD() returns a copy: keep it alive for the sweep
    const Eigen::VectorXd& d = diag_;
    for (Eigen::Index i = 0; i < d.size(); ++i)
      if (!(d[i] > 0.0) || !std::isfinite(d[i]))
        throw SolverError("sparse factorization failed: matrix is not positive definite (pivot " +
                          std::to_string(i) + " is " + std::to_string(d[i]) + ")");
    perm_ = ldlt_.permutationP().indices();
    const auto& L = ldlt_.matrixL().nestedExpression();
    sweep_.n = A.rows();
    sweep_.perm = perm_.size() == A.rows() ? perm_.data() : nullptr;
    sweep_.outer = L.outerIndexPtr();
    sweep_.inner = L.innerIndexPtr();
    sweep_.value = L.valuePtr();
    sweep_.diag = d.data();
  }

  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const { return sweep_.solve(B); }

 private:
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  Eigen::VectorXi perm_;
  Eigen::VectorXd diag_;
  SweepFactor sweep_;
};

#ifdef WS_USE_CHOLMOD
// CHOLMOD through its C API rather than Eigen's CholmodSupport wrappers: those keep one
// cholmod_common inside the solver object and pass it to cholmod_solve from a const solve(),
// and cholmod_solve writes to its common (workspace, status, malloc statistics). Sharing one
// common between threads is therefore a data race. Here the factor is read-only after factor()
// and every solve() call brings its own cholmod_common (cheap: cholmod_start allocates
// nothing), so concurrent solves on one factor are safe.
//
// One right-hand side goes through the supernodal factor (dense kernels, fastest for a single
// column). Several go through a simplicial copy of the same factor with SweepFactor: measured
// on a 50k-vertex mesh, 3.9 ms per column through cholmod_solve with the reference BLAS against
// 2.3 ms per column in one sweep (k = 32). The copy costs about the factor's memory again.
class Cholmod {
 public:
  Cholmod() {
    sequential_openblas();  // probes OpenBLAS once and sets its threads
    cholmod_start(&common_);
    common_.print = 0;  // the library never prints: failures come back as SolverError
  }

  // CHOLMOD's supernodal factorization calls BLAS. Where the system BLAS is OpenBLAS:
  // - its own threads compete with ours (we factor the heat and Poisson systems side by side and
  //   solve batches in parallel): measured on 2 cores, 50k vertices, set-up 705 ms with
  //   OpenBLAS's threads against 540 ms with one, so they are set to one;
  // - built without threads (Debian's libopenblas0-serial) it is not safe to call from two
  //   threads at once: two factorizations side by side came out wrong or "not positive definite"
  //   (measured with that package as the system BLAS, reproduced with CHOLMOD alone in C), so
  //   every CHOLMOD call that reaches it holds blas_lock(). The reference BLAS and OpenBLAS's
  //   threaded builds are safe; the lock is not taken with them.
  // Probed once; true for the sequential OpenBLAS.
  static bool sequential_openblas() {
    static const bool sequential = [] {
      using SetThreads = void (*)(int);
      using GetParallel = int (*)();
      if (auto* f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
        f(1);
      auto* g = reinterpret_cast<GetParallel>(dlsym(RTLD_DEFAULT, "openblas_get_parallel"));
      return g != nullptr && g() == 0;
    }();
    return sequential;
  }
  static std::unique_lock<std::mutex> blas_lock() {
    static std::mutex m;
    return sequential_openblas() ? std::unique_lock<std::mutex>(m) : std::unique_lock<std::mutex>();
  }
  ~Cholmod() {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;

  void factor(const SparseMatrix& A_in) {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    SparseMatrix A = A_in;  // compressed copy with sorted indices, as CHOLMOD expects
    A.makeCompressed();
    cholmod_sparse a{};
    a.nrow = static_cast<std::size_t>(A.rows());
    a.ncol = static_cast<std::size_t>(A.cols());
    a.nzmax = static_cast<std::size_t>(A.nonZeros());
    a.p = A.outerIndexPtr();
    a.i = A.innerIndexPtr();
    a.x = A.valuePtr();
    a.stype = -1;  // symmetric, lower triangle used
    a.itype = CHOLMOD_INT;
    a.xtype = CHOLMOD_REAL;
    a.dtype = CHOLMOD_DOUBLE;
    a.sorted = 1;
    a.packed = 1;
    common_.supernodal = CHOLMOD_SUPERNODAL;
    // AMD only, like the Eigen backend: CHOLMOD's default also tries METIS when AMD's fill
    // looks high, which on these meshes costs more analysis time than it saves.
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_AMD;
    common_.postorder = 1;
    const std::unique_lock<std::mutex> lock = blas_lock();
    factor_ = cholmod_analyze(&a, &common_);
    if (!factor_)
      throw SolverError("CHOLMOD analysis failed (status " + std::to_string(common_.status) + ")");
    const int ok = cholmod_factorize(&a, factor_, &common_);
    if (!ok || common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n) {
      cholmod_free_factor(&factor_, &common_);
      throw SolverError("sparse factorization failed: matrix is not positive definite");
    }
    make_sweep_copy();
  }

  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const {
    if (B.cols() > 1) return sweep_.solve(B);
    cholmod_common common;
    cholmod_start(&common);
    common.print = 0;
    cholmod_dense b{};
    b.nrow = static_cast<std::size_t>(B.rows());
    b.ncol = static_cast<std::size_t>(B.cols());
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = const_cast<double*>(B.data());  // read only
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* x = nullptr;
    {
      const std::unique_lock<std::mutex> lock = blas_lock();
      x = cholmod_solve(CHOLMOD_A, factor_, &b, &common);
    }
    if (!x) {
      const int status = common.status;
      cholmod_finish(&common);
      throw SolverError("CHOLMOD solve failed (status " + std::to_string(status) + ")");
    }
    Eigen::MatrixXd X =
        Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), B.rows(), B.cols());
    cholmod_free_dense(&x, &common);
    cholmod_finish(&common);
    return X;
  }

 private:
  // Supernodal L L^T -> unit lower L and D = diag(L)^2, read straight from the supernodes
  // (cholmod_change_factor to a simplicial factor would cost about as much as the
  // factorization). Supernode s covers columns super[s] .. super[s+1]-1; its row indices are
  // s[pi[s]] ..., the first of them being its own columns, and its values a dense column-major
  // block of (pi[s+1] - pi[s]) rows starting at x[px[s]].
  void make_sweep_copy() {
    const cholmod_factor* f = factor_;
    if (!f->is_super) throw SolverError("CHOLMOD: expected a supernodal factor");
    const int n = static_cast<int>(f->n);
    const int* super = static_cast<const int*>(f->super);
    const int* pi = static_cast<const int*>(f->pi);
    const int* px = static_cast<const int*>(f->px);
    const int* rows = static_cast<const int*>(f->s);
    const double* x = static_cast<const double*>(f->x);
    const int* fperm = static_cast<const int*>(f->Perm);
    outer_.assign(n + 1, 0);
    inner_.clear();
    value_.clear();
    diag_.resize(n);
    for (std::size_t sn = 0; sn < f->nsuper; ++sn) {
      const int k1 = super[sn], k2 = super[sn + 1];
      const int first_row = pi[sn], nrows = pi[sn + 1] - pi[sn];
      for (int jj = 0; jj < k2 - k1; ++jj) {
        const int j = k1 + jj;
        const double* col = x + px[sn] + static_cast<std::ptrdiff_t>(jj) * nrows;
        const double ljj = col[jj];
        if (!(ljj > 0.0) || !std::isfinite(ljj))
          throw SolverError("sparse factorization failed: matrix is not positive definite");
        diag_[j] = ljj * ljj;
        for (int ii = jj + 1; ii < nrows; ++ii) {
          if (col[ii] == 0.0) continue;  // relaxed supernodes store explicit zeros
          inner_.push_back(rows[first_row + ii]);
          value_.push_back(col[ii] / ljj);
        }
        outer_[j + 1] = static_cast<int>(inner_.size());
      }
    }
    // CHOLMOD's Perm lists, for each pivot k, the original row: (P b)[k] = b[Perm[k]]. The sweep
    // wants the inverse map (row i of b goes to position perm[i]).
    perm_.resize(n);
    for (int k = 0; k < n; ++k) perm_[fperm ? fperm[k] : k] = k;
    sweep_.n = n;
    sweep_.perm = perm_.data();
    sweep_.outer = outer_.data();
    sweep_.inner = inner_.data();
    sweep_.value = value_.data();
    sweep_.diag = diag_.data();
  }

  cholmod_common common_{};  // used only by factor() and the destructor
  cholmod_factor* factor_ = nullptr;
  std::vector<int> outer_, inner_, perm_;
  std::vector<double> value_, diag_;
  SweepFactor sweep_;
};
#endif

}  // namespace

struct SparseSPDSolver::Impl {
  EigenLdlt eigen;
#ifdef WS_USE_CHOLMOD
  Cholmod cholmod;
#endif
};

SparseSPDSolver::SparseSPDSolver() : SparseSPDSolver(default_solver_backend()) {}

SparseSPDSolver::SparseSPDSolver(SolverBackend backend)
    : backend_(backend), impl_(std::make_unique<Impl>()) {
  if (!solver_backend_available(backend))
    throw OptionError(std::string("solver backend ") + solver_backend_name(backend) +
                      " is not available in this build (configure with WS_USE_CHOLMOD=ON)");
}

SparseSPDSolver::~SparseSPDSolver() = default;
SparseSPDSolver::SparseSPDSolver(SparseSPDSolver&&) noexcept = default;
SparseSPDSolver& SparseSPDSolver::operator=(SparseSPDSolver&&) noexcept = default;

void SparseSPDSolver::factor(const SparseMatrix& A) {
  if (A.rows() != A.cols()) throw SolverError("sparse factorization: matrix is not square");
  rows_ = 0;
#ifdef WS_USE_CHOLMOD
  if (backend_ == SolverBackend::kCholmod) {
    impl_->cholmod.factor(A);
    rows_ = static_cast<int>(A.rows());
    return;
  }
#endif
  impl_->eigen.factor(A);
  rows_ = static_cast<int>(A.rows());
}

Eigen::MatrixXd SparseSPDSolver::solve(const Eigen::MatrixXd& B) const {
  if (rows_ == 0 && B.rows() != 0) throw SolverError("sparse solve before factor()");
  if (B.rows() != rows_)
    throw SolverError("sparse solve: right-hand side has " + std::to_string(B.rows()) +
                      " rows, the matrix " + std::to_string(rows_));
  if (B.cols() == 0 || rows_ == 0) return Eigen::MatrixXd(B.rows(), B.cols());
#ifdef WS_USE_CHOLMOD
  if (backend_ == SolverBackend::kCholmod) return impl_->cholmod.solve(B);
#endif
  return impl_->eigen.solve(B);
}

Eigen::VectorXd SparseSPDSolver::solve(const Eigen::VectorXd& b) const {
  const Eigen::MatrixXd B = b;
  return solve(B).col(0);
}

}  // namespace ws
