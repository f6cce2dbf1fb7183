"""scripts/bench/stats.py, the benchmark's statistics, against published values and against
simulations whose answer is known: a wrong quantile, a Holm step that stops too late or a
noise floor off by a factor fails here before it moves a number in docs/RESULTS.md."""
import math
import os
import random
import sys
import unittest

from mogwai_test_support import SOURCE_DIR

sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts", "bench"))
import stats  # noqa: E402


class StudentT(unittest.TestCase):
    def test_quantiles_match_the_published_table(self):
        # Two-sided 95 % critical values (any statistics table, e.g. NIST/SEMATECH 1.3.6.7.2).
        for dof, value in ((1, 12.706), (2, 4.303), (4, 2.776), (9, 2.262), (30, 2.042), (1000, 1.962)):
            self.assertAlmostEqual(stats.t_quantile(0.975, dof), value, places=3, msg=f"{dof} degrees of freedom")

    def test_two_sided_p_matches_closed_forms(self):
        # dof 1 is the Cauchy distribution, dof 2 has P(|T| > t) = 1 - t / sqrt(2 + t^2).
        for t in (0.3, 1.0, 2.5, 10.0):
            self.assertAlmostEqual(stats.t_two_sided_p(t, 1), 1.0 - 2.0 * math.atan(t) / math.pi, places=10)
            self.assertAlmostEqual(stats.t_two_sided_p(t, 2), 1.0 - t / math.sqrt(2.0 + t * t), places=10)
        self.assertEqual(stats.t_two_sided_p(0.0, 4), 1.0)

    def test_interval_covers_the_true_mean_95_percent_of_the_time(self):
        # 4,000 intervals of 5 normal draws: coverage 0.95 with a standard error of 0.0034, so
        # the bounds 0.935..0.965 fail a correct interval with probability < 1e-5; normal
        # quantiles instead of t (coverage 0.88) fail.
        rng = random.Random(7)
        covered = 0
        for _ in range(4000):
            mean, half, _, _ = stats.mean_interval([rng.gauss(3.0, 2.0) for _ in range(5)])
            covered += abs(mean - 3.0) <= half
        self.assertGreater(covered / 4000, 0.935)
        self.assertLess(covered / 4000, 0.965)

    def test_ratio_interval_is_symmetric_under_inversion(self):
        a, b = [10.0, 11.0, 10.5, 9.8, 10.2], [5.0, 5.4, 5.1, 5.0, 5.2]
        ratio, low, high = stats.ratio_interval(a, b)
        inverse, ilow, ihigh = stats.ratio_interval(b, a)
        self.assertAlmostEqual(ratio * inverse, 1.0)
        self.assertAlmostEqual(low * ihigh, 1.0)
        self.assertLess(low, ratio)
        self.assertLess(ratio, high)

    def test_one_repeat_is_refused(self):
        with self.assertRaises(ValueError):
            stats.mean_interval([1.0])


class Holm(unittest.TestCase):
    def test_step_down_rejects_in_order_and_stops_at_the_first_failure(self):
        # m = 4: thresholds 0.0125, 0.0167, 0.025, 0.05 in p order.
        rejected, adjusted = stats.holm([0.01, 0.04, 0.03, 0.005])
        self.assertEqual(rejected, [True, False, False, True])
        for value, expected in zip(adjusted, [0.03, 0.06, 0.06, 0.02]):
            self.assertAlmostEqual(value, expected)
        # Bonferroni would keep 0.015 (> 0.05 / 3); Holm rejects it at the second step.
        self.assertEqual(stats.holm([0.001, 0.015, 0.5])[0], [True, True, False])

    def test_familywise_error_stays_below_alpha_under_the_null(self):
        # 2,000 reports of 10 true null hypotheses: at most 5 % of reports reject anything
        # (here about 4.9 %); rejecting at p < 0.05 each would do so in 40 % of them.
        rng = random.Random(11)
        any_rejected = sum(any(stats.holm([rng.random() for _ in range(10)])[0]) for _ in range(2000))
        self.assertLess(any_rejected / 2000, 0.065)


class ReferenceNoiseFloor(unittest.TestCase):
    def test_the_floor_is_what_the_reference_adds_to_relmse(self):
        import numpy as np
        rng = np.random.default_rng(5)
        truth = rng.uniform(0.2, 2.0, size=(128, 128, 3))
        sigma = 0.1 * truth  # per-sample noise of one half reference: R has 7 % relative noise
        a = truth + sigma * rng.standard_normal(truth.shape)
        b = truth + sigma * rng.standard_normal(truth.shape)
        reference = 0.5 * (a + b)
        epsilon = 0.01
        estimate = truth + 0.2 * truth * rng.standard_normal(truth.shape)
        measured = float(((estimate - reference) ** 2 / (reference ** 2 + epsilon)).mean())
        floor, floor_se = stats.reference_noise_floor(a, b, epsilon)
        against_truth = float(((estimate - truth) ** 2 / (truth ** 2 + epsilon)).mean())
        # Var(R) = sigma^2 / 2 = 0.005 truth^2: a floor near 0.005 of the 0.04 + 0.005 measured.
        self.assertAlmostEqual(floor / 0.005, 1.0, delta=0.05)
        self.assertLess(floor_se, 0.0002)
        # Removing it recovers the estimate's own error to first order in the reference's
        # relative noise (here within 5 %); at 20 % noise (a floor of 0.04) the terms of second
        # order in the denominator R^2 are as large as the floor and the subtraction is no cure.
        self.assertLess(abs((measured - floor) / against_truth - 1.0), 0.05)
        self.assertGreater(measured / against_truth - 1.0, 0.1, "without the floor the error is overstated")

    def test_reference_mean_variance_matches_the_spread_of_image_means(self):
        import numpy as np
        rng = np.random.default_rng(9)
        means = []
        for _ in range(200):
            a = 1.0 + 0.5 * rng.standard_normal((32, 32, 1)) * np.ones(3)
            b = 1.0 + 0.5 * rng.standard_normal((32, 32, 1)) * np.ones(3)
            means.append(float((0.5 * (a + b)).mean()))
            estimate = stats.reference_mean_variance(a, b)
        # Var(mean R) = 0.25 / 2 / 1024 = 1.22e-4: the estimate of one pair and the spread of 200 agree.
        self.assertAlmostEqual(estimate / 1.2207e-4, 1.0, delta=0.15)
        self.assertAlmostEqual(float(np.var(means, ddof=1)) / 1.2207e-4, 1.0, delta=0.3)


class CrossHalfRelMSE(unittest.TestCase):
    """stats.cross_relative_mse against the truth of a synthetic image whose reference halves
    have shadow-ray noise (each sample sees the light or not, so a dark half is common) of the
    size of the error measured: the case where the floor subtraction fails."""
    EPSILON = 0.01

    def setUp(self):
        import numpy as np
        rng = np.random.default_rng(11)
        self.truth = rng.uniform(0.05, 1.0, size=(256, 256, 3))
        # A half of 8 samples, each lit with probability 1/2: 35 % relative noise per half.
        self.a, self.b = (self.truth * 2.0 * rng.binomial(8, 0.5, self.truth.shape) / 8.0 for _ in range(2))
        self.reference = 0.5 * (self.a + self.b)
        self.weights = 1.0 / (self.truth ** 2 + self.EPSILON)

    def floor_subtracted(self, estimate):
        """What the reports did: relMSE against R minus the floor the halves measure."""
        return (stats.relative_mse(estimate, self.reference, self.EPSILON)
                - stats.reference_noise_floor(self.a, self.b, self.EPSILON)[0])

    def z_against_truth(self, estimate, value):
        """(value - relMSE against the truth) in standard errors of the cross estimator's terms."""
        import numpy as np
        target = ((estimate - self.truth) ** 2 * self.weights).ravel()
        terms = ((estimate - self.a) * (estimate - self.b) * self.weights).ravel() - target
        return (value - target.mean()) / (terms.std(ddof=1) / np.sqrt(terms.size))

    def test_with_the_references_denominator_it_is_the_floor_subtraction(self):
        import numpy as np
        estimate = self.truth * (1.0 + 0.3 * np.random.default_rng(3).standard_normal(self.truth.shape))
        self.assertAlmostEqual(stats.cross_relative_mse(estimate, self.a, self.b, self.EPSILON),
                               self.floor_subtracted(estimate), places=12)

    def test_the_numerator_is_unbiased_where_the_floor_subtraction_is_not(self):
        import numpy as np
        error = 0.3 * self.truth * np.random.default_rng(4).standard_normal(self.truth.shape)
        for name, estimate in (("an image with an error as large as the reference's noise", self.truth + error),
                               ("a perfect image", self.truth)):
            with self.subTest(name):
                # A denominator independent of the halves (here the truth's): no bias left.
                cross = stats.cross_relative_mse(estimate, self.a, self.b, self.EPSILON, denominator=self.truth)
                self.assertLess(abs(self.z_against_truth(estimate, cross)), 4.0)
                # The floor subtraction (the cross estimator with R as the denominator): many
                # standard errors off, the noisy denominator's bias.
                self.assertGreater(self.z_against_truth(estimate, self.floor_subtracted(estimate)), 10.0)
        floor = stats.reference_noise_floor(self.a, self.b, self.EPSILON)[0]
        truth_rel = float(((error ** 2) * self.weights).mean())
        self.assertGreater(floor, 0.5 * truth_rel, "the case is one where the floor is as large as the error")


class BoxFilteredRelMSE(unittest.TestCase):
    def test_the_box_filter_divides_noise_and_keeps_bias(self):
        import numpy as np
        rng = np.random.default_rng(11)
        truth = np.ones((128, 128, 3))
        noisy = truth + 0.25 * rng.standard_normal((128, 128, 1)) * np.ones(3)
        leaky = truth.copy()
        leaky[:, :64] *= 1.1  # a 10 % leak over half the image, no noise
        epsilon = 0.01
        per_pixel = [stats.relative_mse(x, truth, epsilon) for x in (noisy, leaky)]
        filtered = [stats.relative_mse(stats.box_filter(x, 4), stats.box_filter(truth, 4), epsilon)
                    for x in (noisy, leaky)]
        self.assertGreater(per_pixel[0], 10 * per_pixel[1], "per pixel the noise hides the leak")
        self.assertAlmostEqual(filtered[0] / per_pixel[0], 1.0 / 16.0, delta=0.01)
        self.assertAlmostEqual(filtered[1], per_pixel[1], delta=1e-9)
        self.assertLess(filtered[0], filtered[1], "after the filter the leak is the larger error")

    def test_blocks_average_and_the_remainder_is_dropped(self):
        import numpy as np
        image = np.arange(5 * 6, dtype=np.float64).reshape(5, 6)
        out = stats.box_filter(image, 2)
        self.assertEqual(out.shape, (2, 3))
        self.assertEqual(out[0, 0], (0 + 1 + 6 + 7) / 4)
        self.assertEqual(out[1, 2], (16 + 17 + 22 + 23) / 4)

if __name__ == "__main__":
    unittest.main()
