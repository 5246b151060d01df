// Statistical checks shared by the tests: chi-square goodness of fit with a p-value, per-pixel
// z-tests with Sidak correction (Mitsuba's render-test criterion) and an aggregate z-test.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace gilab::test {

// Regularized upper incomplete gamma Q(a, x): series for x < a + 1, continued fraction above.
inline double gamma_q(double a, double x) {
    if (x <= 0) return 1.0;
    double gln = std::lgamma(a);
    if (x < a + 1) {
        double sum = 1.0 / a, del = sum, ap = a;
        for (int n = 0; n < 10000; ++n) {
            ap += 1;
            del *= x / ap;
            sum += del;
            if (std::abs(del) < std::abs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::abs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        double del = d * c;
        h *= del;
        if (std::abs(del - 1) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

struct Chi2Result {
    double statistic = 0, p_value = 0;
    int dof = 0;
    std::string summary() const {
        return "chi2=" + std::to_string(statistic) + " dof=" + std::to_string(dof) +
               " p=" + std::to_string(p_value);
    }
};

// Observed vs expected counts; bins with expected < 5 are pooled (as in pbrt's and Mitsuba's
// tests).
inline Chi2Result chi2_test(const std::vector<double>& observed,
                            const std::vector<double>& expected) {
    std::vector<size_t> order(observed.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    Chi2Result r;
    double pooled_obs = 0, pooled_exp = 0;
    for (size_t i : order) {
        if (expected[i] < 5) { // includes bins the pdf gives no mass: their samples still count
            pooled_obs += observed[i];
            pooled_exp += expected[i];
            continue;
        }
        double d = observed[i] - expected[i];
        r.statistic += d * d / expected[i];
        ++r.dof;
    }
    if (pooled_exp > 0) {
        double d = pooled_obs - pooled_exp;
        r.statistic += d * d / pooled_exp;
        ++r.dof;
    }
    r.dof -= 1;
    r.p_value = gamma_q(r.dof / 2.0, r.statistic / 2.0);
    return r;
}

// Two-sided p-value of a standard normal z.
inline double normal_p(double z) { return std::erfc(std::abs(z) / std::sqrt(2.0)); }

struct ZTestResult {
    size_t tested = 0, failed = 0;
    std::string first_failure; // index, values and z of the first failing value
    double aggregate_z = 0;    // z of the mean difference over all values
    double mean_a = 0, mean_b = 0;
    double pass_fraction() const { return tested ? 1.0 - double(failed) / double(tested) : 0.0; }
    std::string summary() const {
        return "per-pixel pass " + std::to_string(100 * pass_fraction()) + "% of " +
               std::to_string(tested) +
               (first_failure.empty() ? "" : " (first failure " + first_failure + ")") +
               ", aggregate z " + std::to_string(aggregate_z) + ", means " +
               std::to_string(mean_a) + " vs " + std::to_string(mean_b);
    }
};

// a, b: means; va, vb: variances of those means (vb may be all zero for an exact reference).
// Per value: z = (a - b) / sqrt(va + vb), tested at the Sidak-corrected level for alpha.
// rel_precision: the arithmetic's relative precision (float accumulation), a floor on the
// standard deviation of each value and of the aggregate mean; far below any estimator bias.
inline ZTestResult z_test(const std::vector<float>& a, const std::vector<float>& va,
                          const std::vector<float>& b, const std::vector<float>& vb,
                          double alpha = 0.01, double rel_precision = 1e-5) {
    ZTestResult r;
    size_t n = a.size();
    double alpha_each = 1.0 - std::pow(1.0 - alpha, 1.0 / double(n));
    double sum_d = 0, sum_v = 0;
    for (size_t i = 0; i < n; ++i) {
        double floor = rel_precision * std::abs(double(b[i]));
        double v = std::max(double(va[i]) + double(vb[i]), floor * floor);
        double d = double(a[i]) - double(b[i]);
        r.mean_a += a[i];
        r.mean_b += b[i];
        sum_d += d;
        sum_v += double(va[i]) + double(vb[i]);
        ++r.tested;
        if (v <= 0) {
            if (d != 0 && r.failed++ == 0)
                r.first_failure = "#" + std::to_string(i) + ": " + std::to_string(a[i]) +
                                  " vs exact " + std::to_string(b[i]);
            continue;
        }
        if (normal_p(d / std::sqrt(v)) < alpha_each) {
            if (r.failed++ == 0)
                r.first_failure = "#" + std::to_string(i) + ": " + std::to_string(a[i]) + " vs " +
                                  std::to_string(b[i]) + ", z " + std::to_string(d / std::sqrt(v));
        }
    }
    r.mean_a /= double(n);
    r.mean_b /= double(n);
    double floor = rel_precision * std::abs(r.mean_b);
    double v_mean = sum_v / (double(n) * n) + floor * floor;
    r.aggregate_z = v_mean > 0 ? (sum_d / double(n)) / std::sqrt(v_mean) : (sum_d == 0 ? 0 : 1e30);
    return r;
}

} // namespace gilab::test
