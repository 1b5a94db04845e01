// refine_ceres.cc - the C API of refine.h on top of Ceres Solver.
//
// The only C++ file of biodyn.  Every entry point catches all exceptions
// and turns them into status codes; nothing here prints.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

// GCC 12 reports a false "may be used uninitialized" inside Eigen's
// triangular solves, instantiated by JacobiSVD below.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <glog/logging.h>

#include "refine.h"

namespace {

// Switches glog off once: Ceres logs through it, and without
// InitGoogleLogging glog would write to stderr.  Only FATAL messages
// (which abort anyway) remain.
void
quiet_glog()
{
	static std::once_flag once;

	std::call_once(once, [] {
		FLAGS_logtostderr = false;
		FLAGS_alsologtostderr = false;
		FLAGS_stderrthreshold = google::GLOG_FATAL;
		FLAGS_minloglevel = google::GLOG_FATAL;
		FLAGS_v = -1;
	});
}

void
set_message(refine_summary *s, const std::string &text)
{
	std::snprintf(s->message, sizeof s->message, "%s", text.c_str());
}

bool
all_finite(const double *v, size_t k)
{
	for (size_t i = 0; i < k; i++)
		if (!std::isfinite(v[i]))
			return false;
	return true;
}

// The callback's last evaluation.  Ceres sees m residual blocks of one
// residual each (so that a robust loss acts on each residual, not on
// their sum of squares); they all read r and J from here, and the
// callback runs once per point.  The mutex keeps one caller at a time.
struct Evaluation {
	Evaluation(int n, int m, refine_residual_fn f, void *ctx)
	    : n(n), m(m), f(f), ctx(ctx), x(n), r(m), J((size_t)m * n) {}

	// Makes r (and J if want_jac) current for xp; false when xp is
	// infeasible.  Call with mu held.
	bool
	at(const double *xp, bool want_jac)
	{
		if (valid && std::memcmp(xp, x.data(), sizeof(double) * n) == 0 &&
		    (have_jac || !want_jac))
			return ok;
		std::memcpy(x.data(), xp, sizeof(double) * n);
		valid = true;
		have_jac = want_jac;
		ok = f(xp, r.data(), want_jac ? J.data() : nullptr, ctx) == 0 &&
		    all_finite(r.data(), m) &&
		    (!want_jac || all_finite(J.data(), J.size()));
		return ok;
	}

	const int n, m;
	refine_residual_fn f;
	void *ctx;
	std::vector<double> x, r, J;
	bool valid = false, have_jac = false, ok = false;
	std::mutex mu;
};

// Residual i of the callback, with its row of the analytic Jacobian.  A
// failed or non-finite evaluation returns false, which makes Ceres reject
// the step.
class ResidualCost : public ceres::CostFunction {
public:
	ResidualCost(Evaluation *e, int i) : e_(e), i_(i)
	{
		set_num_residuals(1);
		mutable_parameter_block_sizes()->push_back(e->n);
	}

	bool
	Evaluate(double const *const *p, double *r, double **jac) const override
	{
		double *row = jac ? jac[0] : nullptr;
		std::lock_guard<std::mutex> lock(e_->mu);

		if (!e_->at(p[0], row != nullptr))
			return false;
		r[0] = e_->r[i_];
		if (row)
			std::memcpy(row, e_->J.data() + (size_t)i_ * e_->n,
			    sizeof(double) * e_->n);
		return true;
	}

private:
	Evaluation *e_;
	int i_;
};

// Relays progress and the stop flag; remembers that it asked to stop.
class Watch : public ceres::IterationCallback {
public:
	explicit Watch(const refine_options *o) : o_(o) {}

	ceres::CallbackReturnType
	operator()(const ceres::IterationSummary &it) override
	{
		// a solve that gained less than stall_rel of its cost over
		// the last stall_iter iterations ends there (refine.h)
		if (o_->stall_iter > 0) {
			size_t k;

			hist_.push_back(it.cost);
			k = hist_.size();
			if (k > (size_t)o_->stall_iter && it.cost >
			    (1.0 - o_->stall_rel) * hist_[k - 1 - o_->stall_iter])
				return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
		}
		if (o_->progress &&
		    o_->progress(it.iteration, it.cost, o_->progress_ctx)) {
			stopped = true;
			return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
		}
		if (o_->stop && *o_->stop) {
			stopped = true;
			return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
		}
		return ceres::SOLVER_CONTINUE;
	}

	bool stopped = false;

private:
	const refine_options *o_;
	std::vector<double> hist_;
};

// sum r^2 at x through the callback, or NAN when it fails.
double
ssq_at(const double *x, int m, refine_residual_fn f, void *ctx,
    std::vector<double> &r)
{
	double sum = 0.0;

	if (f(x, r.data(), nullptr, ctx) != 0 || !all_finite(r.data(), m))
		return NAN;
	for (int i = 0; i < m; i++)
		sum += r[i] * r[i];
	return sum;
}


// How far x is from a stationary point of the cost within the bounds:
// the largest cosine between the residuals and the Jacobian's column of
// a variable not held by an active bound (under a robust loss both
// weighted by sqrt(rho'), as Ceres' own gradient is).  Its square is the
// share of the cost that a Gauss-Newton step in that one variable would
// remove, so it is 0 at a stationary point whatever the units of the
// variables.  NaN when it cannot be told.
double
off_stationary(const refine_options *o, int n, const double *x,
    const double *lo, const double *hi, int m, refine_residual_fn f,
    void *ctx)
{
	std::vector<double> r(m), jac((size_t)m * n), w(m, 1.0);

	if (f(x, r.data(), jac.data(), ctx) != 0 || !all_finite(r.data(), m) ||
	    !all_finite(jac.data(), jac.size()))
		return NAN;
	for (int i = 0; i < m; i++) {
		double s = r[i] * r[i], a2 = o->loss_scale * o->loss_scale;

		if (o->loss == REFINE_LOSS_HUBER && s > a2)
			w[i] = std::sqrt(o->loss_scale / std::sqrt(s));
		else if (o->loss == REFINE_LOSS_CAUCHY)
			w[i] = std::sqrt(1.0 / (1.0 + s / a2));
		r[i] *= w[i];
	}
	double rr = 0.0;
	for (int i = 0; i < m; i++)
		rr += r[i] * r[i];
	if (rr == 0.0)
		return 0.0;
	double worst = 0.0;
	for (int j = 0; j < n; j++) {
		double g = 0.0, c = 0.0;

		for (int i = 0; i < m; i++) {
			double e = w[i] * jac[(size_t)i * n + j];

			g += e * r[i];
			c += e * e;
		}
		bool held = (lo && std::isfinite(lo[j]) && x[j] <= lo[j] &&
		    g > 0.0) || (hi && std::isfinite(hi[j]) && x[j] >= hi[j] &&
		    g < 0.0);
		// A step below the parameter tolerance cannot be resolved.
		double step = std::fabs(g) / c;
		if (!held && c > 0.0 && step > o->parameter_tol *
		    (std::fabs(x[j]) + o->parameter_tol))
			worst = std::max(worst, std::fabs(g) / std::sqrt(c * rr));
	}
	return worst;
}

// A point is stationary when no one variable's Gauss-Newton step would
// remove more than STATIONARY_SHARE of the cost (off_stationary^2).
const double STATIONARY_SHARE = 1e-10;

// The refine's end in biodyn's words, and whether it converged.  Ceres'
// CONVERGENCE on a small step or a small decrease counts only at a
// stationary point: on an ill-conditioned problem the step can shrink
// long before the gradient does, and another refine then goes on.
int
say_end(refine_summary *s, const ceres::Solver::Summary &cs, double off)
{
	const std::string &why = cs.message;

	if (cs.termination_type == ceres::NO_CONVERGENCE) {
		set_message(s, why.rfind("Maximum solver time", 0) == 0 ?
		    "stopped: the time limit came first, not converged" :
		    "stopped: the iteration cap came first, not converged");
		return 0;
	}
	if (cs.termination_type != ceres::CONVERGENCE) {
		set_message(s, "stopped by its caller");
		return 0;
	}
	if (why.rfind("Gradient tolerance", 0) == 0 ||
	    off * off <= STATIONARY_SHARE) {
		set_message(s, "converged: at a stationary point (the gradient "
		    "and the step both small)");
		return 1;
	}
	set_message(s, why.rfind("Function tolerance", 0) == 0 ?
	    "stopped: the objective stopped falling before the gradient "
	    "became small (not a minimum proven; 'refine' may go on)" :
	    "stopped: the step became too small before the gradient did "
	    "(not a minimum proven; 'refine' may go on)");
	return 0;
}

bool
options_ok(const refine_options *o)
{
	return o->max_iter >= 0 && o->time_limit_s >= 0.0 &&
	    (o->loss == REFINE_LOSS_NONE || o->loss == REFINE_LOSS_HUBER ||
	    o->loss == REFINE_LOSS_CAUCHY) && o->loss_scale > 0.0 &&
	    o->null_tol >= 0.0 && o->threads >= 0 && o->stall_iter >= 0 &&
	    o->stall_rel >= 0.0 && o->stall_rel < 1.0;
}

// Covariance (ceres::Covariance, DENSE_SVD with truncation at null_tol)
// and the singular value analysis of J at x.  Fills s; never fails the
// solve.
void
analyse(const refine_options *o, ceres::Problem &problem, int n, double *x,
    int m, refine_residual_fn f, void *ctx, refine_summary *s)
{
	std::vector<double> r(m), J((size_t)m * n);

	s->covariance = (double *)std::malloc(sizeof(double) * n * n);
	s->singular_values = (double *)std::malloc(sizeof(double) * n);
	s->null_space = (double *)std::malloc(sizeof(double) * n * n);
	if (!s->covariance || !s->singular_values || !s->null_space)
		throw std::bad_alloc();
	if (f(x, r.data(), J.data(), ctx) != 0 ||
	    refine_jacobian_analysis(m, n, J.data(), o->null_tol,
	    s->singular_values, &s->rank, s->null_space, &s->nnull) != BD_OK) {
		set_message(s, std::string(s->message) +
		    "; no Jacobian analysis: the Jacobian cannot be evaluated");
		return;
	}
	ceres::Covariance::Options co;
	co.algorithm_type = ceres::DENSE_SVD;
	co.null_space_rank = -1;
	co.min_reciprocal_condition_number = o->null_tol * o->null_tol;
	co.num_threads = o->threads > 0 ? o->threads : 1;
	ceres::Covariance cov(co);
	std::vector<std::pair<const double *, const double *>> blocks;
	blocks.emplace_back(x, x);
	if (cov.Compute(blocks, &problem) &&
	    cov.GetCovarianceBlock(x, x, s->covariance))
		s->have_covariance = 1;
	else
		set_message(s, std::string(s->message) +
		    "; the covariance could not be computed");
}

int
solve(const refine_options *o, int n, double *x, const double *lo,
    const double *hi, int m, refine_residual_fn f, void *ctx,
    refine_summary *s)
{
	std::vector<double> r(m);

	for (int j = 0; j < n; j++) {
		double l = lo ? lo[j] : -HUGE_VAL, h = hi ? hi[j] : HUGE_VAL;

		if (std::isnan(l) || std::isnan(h) || l > h ||
		    !std::isfinite(x[j])) {
			set_message(s, "variable " + std::to_string(j + 1) +
			    ": bad start or bounds");
			return BD_ERR_INVAL;
		}
		x[j] = x[j] < l ? l : x[j] > h ? h : x[j];
	}
	s->initial_ssq = ssq_at(x, m, f, ctx, r);
	if (std::isnan(s->initial_ssq)) {
		set_message(s, "the starting point is infeasible");
		return BD_ERR_INVAL;
	}

	// One loss shared by all blocks, so the problem must not own it.
	std::unique_ptr<ceres::LossFunction> loss;
	if (o->loss == REFINE_LOSS_HUBER)
		loss.reset(new ceres::HuberLoss(o->loss_scale));
	else if (o->loss == REFINE_LOSS_CAUCHY)
		loss.reset(new ceres::CauchyLoss(o->loss_scale));
	Evaluation eval(n, m, f, ctx);
	ceres::Problem::Options po;
	po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
	ceres::Problem problem(po);	// owns the cost functions
	for (int i = 0; i < m; i++)
		problem.AddResidualBlock(new ResidualCost(&eval, i), loss.get(),
		    x);
	for (int j = 0; j < n; j++) {
		if (lo && std::isfinite(lo[j]))
			problem.SetParameterLowerBound(x, j, lo[j]);
		if (hi && std::isfinite(hi[j]))
			problem.SetParameterUpperBound(x, j, hi[j]);
	}

	ceres::Solver::Options so;
	so.minimizer_type = ceres::TRUST_REGION;
	so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
	so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
	so.max_num_iterations = o->max_iter;
	so.max_solver_time_in_seconds =
	    o->time_limit_s > 0.0 ? o->time_limit_s : 1e9;
	so.function_tolerance = o->function_tol;
	so.gradient_tolerance = o->gradient_tol;
	so.parameter_tolerance = o->parameter_tol;
	so.num_threads = o->threads > 0 ? o->threads : 1;
	so.minimizer_progress_to_stdout = false;
	so.logging_type = ceres::SILENT;
	Watch watch(o);
	so.callbacks.push_back(&watch);

	ceres::Solver::Summary cs;
	ceres::Solve(so, &problem, &cs);

	s->initial_cost = cs.initial_cost;
	s->final_cost = cs.final_cost;
	// cs.iterations starts with iteration 0, the starting point.
	s->iterations = cs.iterations.empty() ? 0 :
	    (int)cs.iterations.size() - 1;
	s->time_s = cs.total_time_in_seconds;
	s->converged = say_end(s, cs, cs.termination_type ==
	    ceres::CONVERGENCE ? off_stationary(o, n, x, lo, hi, m, f, ctx) :
	    NAN);

	int status;
	switch (cs.termination_type) {
	case ceres::CONVERGENCE:
		status = BD_OK;
		break;
	case ceres::NO_CONVERGENCE:
		status = BD_OK;
		break;
	case ceres::USER_SUCCESS:
		status = watch.stopped ? BD_ERR_INTERRUPTED : BD_OK;
		break;
	default:
		return BD_ERR_SOLVER;
	}
	s->final_ssq = ssq_at(x, m, f, ctx, r);
	if (std::isnan(s->final_ssq)) {
		set_message(s, std::string(s->message) +
		    "; the result is infeasible");
		return BD_ERR_SOLVER;
	}
	if (o->want_covariance && status == BD_OK)
		analyse(o, problem, n, x, m, f, ctx, s);
	return status;
}

} // namespace

extern "C" refine_options
refine_default_options(void)
{
	refine_options o;

	std::memset(&o, 0, sizeof o);
	o.max_iter = 200;
	o.time_limit_s = 0.0;
	o.loss = REFINE_LOSS_NONE;
	o.loss_scale = 1.0;
	o.function_tol = 1e-10;
	o.gradient_tol = 1e-12;
	o.parameter_tol = 1e-10;
	o.want_covariance = 0;
	o.null_tol = 1e-7;
	o.threads = 0;
	o.stall_iter = 0;
	o.stall_rel = 0.0;
	o.stop = nullptr;
	o.progress = nullptr;
	o.progress_ctx = nullptr;
	return o;
}

extern "C" void
refine_summary_free(refine_summary *s)
{
	if (s == nullptr)
		return;
	std::free(s->covariance);
	std::free(s->singular_values);
	std::free(s->null_space);
	s->covariance = s->singular_values = s->null_space = nullptr;
	s->have_covariance = 0;
}

extern "C" int
refine_solve(const refine_options *o, int n, double *x, const double *lo,
    const double *hi, int m, refine_residual_fn f, void *ctx,
    refine_summary *s)
{
	refine_options def = refine_default_options();
	refine_summary local;
	int status;

	if (o == nullptr)
		o = &def;
	if (s == nullptr)
		s = &local;
	std::memset(s, 0, sizeof *s);
	s->n = n;
	s->initial_cost = s->final_cost = NAN;
	s->initial_ssq = s->final_ssq = NAN;
	if (n < 1 || m < 1 || x == nullptr || f == nullptr || !options_ok(o)) {
		set_message(s, "bad sizes or options");
		status = BD_ERR_INVAL;
	} else {
		try {
			quiet_glog();
			status = solve(o, n, x, lo, hi, m, f, ctx, s);
		} catch (const std::bad_alloc &) {
			set_message(s, "out of memory");
			status = BD_ERR_NOMEM;
		} catch (const std::exception &e) {
			set_message(s, std::string("solver: ") + e.what());
			status = BD_ERR_SOLVER;
		} catch (...) {
			set_message(s, "solver: unknown exception");
			status = BD_ERR_SOLVER;
		}
	}
	s->status = status;
	if (s == &local)
		refine_summary_free(s);
	return status;
}

extern "C" int
refine_jacobian_analysis(int m, int n, const double *jac, double rel_tol,
    double *sv, int *rank, double *null_space, int *nnull)
{
	typedef Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
	    Eigen::RowMajor> RowMatrix;

	if (m < 1 || n < 1 || jac == nullptr || !(rel_tol >= 0.0) ||
	    !all_finite(jac, (size_t)m * n))
		return BD_ERR_INVAL;
	try {
		Eigen::MatrixXd A = Eigen::Map<const RowMatrix>(jac, m, n);
		Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
		const Eigen::VectorXd &d = svd.singularValues();
		const Eigen::MatrixXd &V = svd.matrixV();
		int k = (int)d.size(), r = 0;

		for (int i = 0; i < k; i++)
			if (d(i) > 0.0 && d(i) > rel_tol * d(0))
				r++;
		if (sv)
			for (int i = 0; i < n; i++)
				sv[i] = i < k ? d(i) : 0.0;
		if (rank)
			*rank = r;
		if (nnull)
			*nnull = n - r;
		if (null_space)
			for (int c = r; c < n; c++) {
				double *row = null_space + (size_t)(c - r) * n;
				int big = 0;

				for (int j = 0; j < n; j++)
					if (std::fabs(V(j, c)) >
					    std::fabs(V(big, c)) * (1 + 1e-12))
						big = j;
				double sign = V(big, c) < 0.0 ? -1.0 : 1.0;
				for (int j = 0; j < n; j++)
					row[j] = sign * V(j, c);
			}
	} catch (const std::bad_alloc &) {
		return BD_ERR_NOMEM;
	} catch (...) {
		return BD_ERR_SOLVER;
	}
	return BD_OK;
}
