#include "core/linear_solver.hpp"

#include "core/error.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/UmfPackSupport>
#include <mutex>
#include <type_traits>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace beatfield {
namespace {

// Every numeric factorization allocates its LU anew (1.1 GB on the coarse heart). glibc serves
// blocks that large by mmap, and returns freed memory at the heap's top to the system once it
// exceeds the trim threshold, so a factorization page-faulted its workspace in again (zeroed
// pages): on the Land beam 60% of the run (102 s against 43 s); on the coarse heart's unloading,
// with a 1 GB threshold, 7.2 M page faults and 103 s of system time against 1.8 M and 48 s with
// trimming off. Freed heap memory is kept and reused instead.
void keep_freed_memory() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_MAX, 0);        // large blocks from the heap, not fresh mappings
    mallopt(M_TRIM_THRESHOLD, -1); // freed memory stays with the process
  });
#endif
}

// CHOLMOD's supernodal LL' that can also analyse a pattern with a given fill-reducing ordering.
class CholmodLlt : public Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> {
public:
  // The ordering of the last analysis (fill-reducing, postordered).
  std::vector<int> ordering() const {
    const int* p = static_cast<const int*>(m_cholmodFactor->Perm);
    return std::vector<int>(p, p + m_cholmodFactor->n);
  }
  // The symbolic analysis of A on `perm` instead of the ordering methods: for a pattern close to
  // the analysed one the old ordering fills it about as well, and METIS is most of an analysis.
  void analyze_with(const SparseMatrix& A, std::vector<int> perm) {
    cholmod_common& common = cholmod(); // the wrapper's own, private in this class
    if (m_cholmodFactor) cholmod_free_factor(&m_cholmodFactor, &common);
    cholmod_sparse view = Eigen::viewAsCholmod(A.selfadjointView<Eigen::Lower>());
    const auto methods = common.nmethods;
    const auto ordering = common.method[0].ordering;
    common.nmethods = 1, common.method[0].ordering = CHOLMOD_GIVEN;
    m_cholmodFactor = cholmod_analyze_p(&view, perm.data(), nullptr, 0, &common);
    common.nmethods = methods, common.method[0].ordering = ordering;
    if (!m_cholmodFactor) throw Error("cholmod: the analysis with a given ordering failed");
    m_isInitialized = true, m_info = Eigen::Success;
    m_analysisIsOk = true, m_factorizationIsOk = false;
  }
  // Entries of the factor of the last analysis.
  double factor_entries() { return cholmod().lnz; }
};

// Direct solver over an Eigen SuiteSparse wrapper: the symbolic analysis (ordering, supernodes)
// is kept across numeric factorizations.
template <class Factorization> class DirectSolver final : public LinearSolver {
public:
  DirectSolver(std::string name, std::string failure)
      : name_(std::move(name)), failure_(std::move(failure)) {
    // Finite-element matrices have a symmetric pattern: UMFPACK's symmetric strategy (AMD on
    // A + A^T, diagonal pivots preferred) fills far less than its default column ordering.
    // No iterative refinement in the solves: each step costs another solve and a product, and
    // the Newton and Krylov iterations that use these solves correct the rounding anyway. The
    // ordering is the least-fill one of AMD and METIS (nested dissection wins on 3D solids, by
    // half on the Land ellipsoid), tried once per analysis.
    if constexpr (std::is_same_v<Factorization, Eigen::UmfPackLU<SparseMatrix>>) {
      f_.umfpackControl()(UMFPACK_STRATEGY) = UMFPACK_STRATEGY_SYMMETRIC;
      f_.umfpackControl()(UMFPACK_IRSTEP) = 0;
      f_.umfpackControl()(UMFPACK_ORDERING) = UMFPACK_ORDERING_BEST;
    }
    // CHOLMOD by default orders with AMD and, where that fills much (always on 3D meshes), tries
    // METIS as well and keeps it: on the coarse torso conductor (93k nodes) METIS alone gives the
    // same factor (23M entries, half AMD's) without the 0.3-0.5 s AMD trial, which the moving
    // heart's forward pays every frame.
    if constexpr (std::is_same_v<Factorization, CholmodLlt>) {
      f_.cholmod().nmethods = 1;
      f_.cholmod().method[0].ordering = CHOLMOD_METIS;
    }
  }
  void analyze(const SparseMatrix& A) override {
    A_ = A;
    f_.analyzePattern(A_);
  }
  void factorize(const SparseMatrix& A) override {
    // Eigen's UMFPACK wrapper keeps pointers to the matrix for its solves: hold our own copy so
    // the factorization stays usable after the caller's matrix changes.
    A_ = A;
    f_.factorize(A_);
    if (f_.info() != Eigen::Success)
      throw Error(name_ + ": " + failure_ + " (factorization failed)");
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override { x = f_.solve(b); }
  std::string name() const override { return name_; }
  Factorization& factorization() { return f_; }

private:
  SparseMatrix A_;
  Factorization f_;
  std::string name_, failure_;
};

// Preconditioned CG on a row-major copy of the matrix: Eigen multithreads the row-major sparse
// product (OpenMP), and with Lower|Upper it uses the full symmetric matrix.
template <class Preconditioner> class CgSolver final : public LinearSolver {
public:
  CgSolver(const LinearSolverOptions& o, std::string name) : name_(std::move(name)) {
    cg_.setTolerance(o.relative_tolerance);
    cg_.setMaxIterations(o.max_iterations);
  }
  void analyze(const SparseMatrix& A) override {
    A_ = A;
    cg_.analyzePattern(A_);
  }
  void factorize(const SparseMatrix& A) override {
    A_ = A;
    cg_.factorize(A_);
    if (cg_.info() != Eigen::Success)
      throw Error(name_ + ": the preconditioner could not be built");
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    if (x.size() != b.size()) x.setZero(b.size());
    x = cg_.solveWithGuess(b, x);
    if (cg_.info() != Eigen::Success)
      throw Error(name_ + ": no convergence in " + std::to_string(cg_.iterations()) +
                  " iterations (relative residual " + std::to_string(cg_.error()) + ")");
  }
  std::string name() const override { return name_; }
  int last_iterations() const override { return static_cast<int>(cg_.iterations()); }

private:
  using RowMajorMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  RowMajorMatrix A_;
  Eigen::ConjugateGradient<RowMajorMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
  std::string name_;
};

// A CHOLMOD factor of an earlier matrix as the preconditioner of CG on the current one: for a
// sequence of nearby matrices (a conductor whose heart moves a little per frame) a few solves with
// the old factor cost less than a numeric factorization (about 40 solves on the coarse torso).
// The stopping test is on the preconditioned residual, sqrt(r . M^-1 r) against that of the
// right-hand side: with M close to A that is the error's energy norm, which the plain residual of
// an ill-conditioned conductance matrix is not.
class KeptCholmodSolver final : public LinearSolver {
public:
  explicit KeptCholmodSolver(const LinearSolverOptions& o)
      : options_(o), factor_("cholmod", "the matrix is not symmetric positive definite") {}
  // A new pattern with a factor at hand: the analysis waits for the next refactorization, and
  // until then the old factor preconditions CG on the new matrices too.
  void analyze(const SparseMatrix& A) override {
    if (factorized_)
      analysis_due_ = true;
    else
      analyze_with_metis(A);
  }
  void factorize(const SparseMatrix& A) override {
    A_ = A;
    kept_ = factorized_ && last_iterations_ <= options_.kept_factor_iterations;
    if (!kept_) refactorize();
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    if (!kept_ || !conjugate_gradients(b, x)) {
      if (kept_) refactorize();
      factor_.solve(b, x);
      last_iterations_ = 1;
    }
  }
  std::string name() const override { return "cholmod-kept"; }
  int last_iterations() const override { return last_iterations_; }

private:
  void analyze_with_metis(const SparseMatrix& A) {
    factor_.analyze(A);
    ordered_entries_ = factor_.factorization().factor_entries();
  }
  // A pattern changed by a few cells (flips in the layer) keeps the last ordering: on the coarse
  // conductor that saves METIS's 1 s of a 3 s refactorization. A new ordering once the fill has
  // grown by a tenth over the one METIS gave.
  void refactorize() {
    if (analysis_due_) {
      CholmodLlt& f = factor_.factorization();
      if (f.rows() == A_.rows()) f.analyze_with(A_, f.ordering());
      if (f.rows() != A_.rows() || f.factor_entries() > kFillGrowth * ordered_entries_)
        analyze_with_metis(A_);
      analysis_due_ = false;
    }
    factor_.factorize(A_);
    factorized_ = true, kept_ = false;
  }
  static constexpr double kFillGrowth = 1.1;
  // Preconditioned CG from zero; false when it does not converge in max_iterations.
  bool conjugate_gradients(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    x = Eigen::VectorXd::Zero(b.size());
    Eigen::VectorXd r = b, z, q;
    factor_.solve(r, z);
    double rz = r.dot(z);
    const double stop = options_.relative_tolerance * options_.relative_tolerance * rz;
    Eigen::VectorXd d = z;
    last_iterations_ = 0;
    for (int k = 0; rz > stop; ++k) {
      if (k == options_.max_iterations) return false;
      q.noalias() = A_ * d;
      const double alpha = rz / d.dot(q);
      x += alpha * d, r -= alpha * q;
      factor_.solve(r, z);
      const double rz_next = r.dot(z);
      d = z + (rz_next / rz) * d;
      rz = rz_next;
      last_iterations_ = k + 1;
    }
    return true;
  }

  LinearSolverOptions options_;
  DirectSolver<CholmodLlt> factor_;
  SparseMatrix A_;
  double ordered_entries_ = 0; // factor entries of the last METIS analysis
  bool factorized_ = false, kept_ = false, analysis_due_ = false;
  int last_iterations_ = 1;
};

// CHOLMOD's LDL' (simplicial), for symmetric matrices that are not positive definite.
class CholmodLdlt : public Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> {
public:
  CholmodLdlt() { setMode(Eigen::CholmodLDLt); }
};

} // namespace

std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverOptions& o) {
  keep_freed_memory();
  if (o.kind == "cholmod")
    return std::make_unique<DirectSolver<CholmodLlt>>(
        "cholmod", "the matrix is not symmetric positive definite");
  if (o.kind == "cholmod-kept") return std::make_unique<KeptCholmodSolver>(o);
  if (o.kind == "ldlt") // symmetric indefinite without pivoting (quasi-definite saddle points)
    return std::make_unique<DirectSolver<CholmodLdlt>>("ldlt", "a zero pivot appeared");
  if (o.kind == "umfpack")
    return std::make_unique<DirectSolver<Eigen::UmfPackLU<SparseMatrix>>>("umfpack",
                                                                          "the matrix is singular");
  if (o.kind == "cg")
    return std::make_unique<CgSolver<Eigen::DiagonalPreconditioner<double>>>(o, "cg");
  if (o.kind == "cg-ichol")
    return std::make_unique<CgSolver<Eigen::IncompleteCholesky<double, Eigen::Lower>>>(o,
                                                                                       "cg-ichol");
  throw Error("unknown linear solver '" + o.kind +
              "' (allowed: cholmod, cholmod-kept, ldlt, umfpack, cg, cg-ichol)");
}

} // namespace beatfield
