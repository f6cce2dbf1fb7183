"""The statistics the benchmark reports with: Student-t intervals over independent repeats,
two-sided t tests, Holm's step-down correction for many tests in one report, and the noise
floor a reference adds to relMSE, estimated from two independent half references.

Standard library only (numpy arrays are accepted where noted): the benchmark runs on Debian's
python3 with numpy and matplotlib, without scipy.
"""
import math


def _log_beta(a, b):
    return math.lgamma(a) + math.lgamma(b) - math.lgamma(a + b)


def _beta_continued_fraction(a, b, x):
    """The continued fraction of the regularized incomplete beta function (modified Lentz)."""
    tiny, eps = 1e-300, 1e-15
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 400):
        m2 = 2 * m
        for numerator in (m * (b - m) * x / ((qam + m2) * (a + m2)),
                          -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < eps:
            return h
    raise ArithmeticError(f"incomplete beta I_x({a}, {b}) at x = {x} did not converge")


def regularized_incomplete_beta(a, b, x):
    if not 0.0 <= x <= 1.0:
        raise ValueError(f"incomplete beta: x = {x} is outside [0, 1]")
    if x in (0.0, 1.0):
        return x
    front = math.exp(a * math.log(x) + b * math.log1p(-x) - _log_beta(a, b))
    # The fraction converges fast on the side of the mean; use the symmetry on the other.
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _beta_continued_fraction(a, b, x) / a
    return 1.0 - front * _beta_continued_fraction(b, a, 1.0 - x) / b


def t_two_sided_p(t, dof):
    """P(|T| >= |t|) for Student's t with `dof` degrees of freedom."""
    if dof <= 0:
        raise ValueError(f"t test: {dof} degrees of freedom; a test needs at least two repeats")
    if math.isinf(t):
        return 0.0
    return regularized_incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t))


def t_quantile(probability, dof):
    """The t with P(T <= t) = probability (bisection on the CDF: exact to 1e-12)."""
    if not 0.5 <= probability < 1.0:
        raise ValueError(f"t quantile: probability {probability} outside [0.5, 1)")
    low, high = 0.0, 1.0
    while 1.0 - 0.5 * t_two_sided_p(high, dof) < probability:
        high *= 2.0
    for _ in range(200):
        mid = 0.5 * (low + high)
        if 1.0 - 0.5 * t_two_sided_p(mid, dof) < probability:
            low = mid
        else:
            high = mid
        if high - low < 1e-12 * max(1.0, high):
            break
    return 0.5 * (low + high)


def mean_interval(values, confidence=0.95, extra_variance=0.0):
    """(mean, half-width, standard error, p-value of mean = 0) over independent repeats: the
    Student-t interval with n - 1 degrees of freedom. `extra_variance` is the variance of a
    shared offset known from elsewhere (a reference's own error), added to the squared
    standard error; the degrees of freedom stay those of the repeats (conservative)."""
    values = [float(v) for v in values]
    n = len(values)
    if n < 2:
        raise ValueError(f"an interval needs at least two independent repeats, got {n}")
    mean = sum(values) / n
    variance = sum((v - mean) ** 2 for v in values) / (n - 1)
    se = math.sqrt(variance / n + extra_variance)
    half = t_quantile(0.5 + 0.5 * confidence, n - 1) * se
    p = 1.0 if mean == 0.0 and se == 0.0 else (0.0 if se == 0.0 else t_two_sided_p(mean / se, n - 1))
    return mean, half, se, p


def ratio_interval(numerators, denominators, confidence=0.95):
    """A ratio of paired repeats (numerator_i / denominator_i, e.g. ms of two configurations
    that rendered round-robin in repeat i): the interval of the mean log ratio, exponentiated,
    so it is the same whichever way round the ratio is taken. Returns (ratio, low, high)."""
    logs = [math.log(a / b) for a, b in zip(numerators, denominators)]
    mean, half, _, _ = mean_interval(logs, confidence)
    return math.exp(mean), math.exp(mean - half), math.exp(mean + half)


def holm(p_values, alpha=0.05):
    """Holm's step-down procedure: which of the hypotheses to reject so that the chance of any
    false rejection among them all stays at most alpha. Returns (rejected, adjusted p) lists in
    the input order."""
    order = sorted(range(len(p_values)), key=lambda i: p_values[i])
    m = len(p_values)
    rejected, adjusted = [False] * m, [1.0] * m
    running, still_rejecting = 0.0, True
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
        still_rejecting = still_rejecting and p_values[i] <= alpha / (m - rank)
        rejected[i] = still_rejecting
    return rejected, adjusted


def reference_noise_floor(half_a, half_b, epsilon):
    """The relMSE a reference R = (A + B) / 2 adds by its own noise, from its two independent
    halves A and B (numpy arrays of equal shape): E[(A - B)^2] = 2 Var(A) = 4 Var(R) per
    pixel, so the floor is mean((A - B)^2 / 4 / (R^2 + epsilon)), the relMSE's own form. An
    estimate x independent of R has E[relMSE(x, R)] = relMSE(x, truth) + floor (to first
    order in the reference's relative noise: the floor itself), so subtracting it leaves the
    estimate's error alone while the floor is small (at 0.005 the rest is within 2 %; at 0.04
    the terms of second order, from noise in the denominator, are as large as the floor).
    Returns (floor, its standard error over pixels)."""
    import numpy as np
    reference = 0.5 * (half_a + half_b)
    terms = (0.25 * (half_a - half_b) ** 2 / (reference ** 2 + epsilon)).ravel()
    terms = terms[np.isfinite(terms)]
    return float(terms.mean()), float(terms.std(ddof=1) / math.sqrt(terms.size))


def reference_mean_variance(half_a, half_b):
    """Variance of R's image mean from its halves (arrays of shape (..., channels)):
    DirectLighting's pixels are independent, its channels are not (one light sample lights all
    three), so per pixel the channel mean: Var(mean R) = mean over pixels of Var(R_p) / pixels,
    Var(R_p) estimated by (A_p - B_p)^2 / 4."""
    import numpy as np
    d = (half_a - half_b).mean(axis=-1).ravel()
    d = d[np.isfinite(d)]
    return float((0.25 * d * d).mean() / d.size)


def box_filter(image, block):
    """The mean of each block × block square of `image` (height, width, ...): an image `block`
    times smaller each way (rows and columns beyond a multiple of `block` are dropped). relMSE
    after it is the error a denoiser cannot remove: averaging 16 pixels divides independent
    noise by about 16 but leaves a bias (a light leak, a missing shadow) as large as it was."""
    import numpy as np
    h, w = (image.shape[0] // block) * block, (image.shape[1] // block) * block
    cropped = np.asarray(image)[:h, :w]
    return cropped.reshape(h // block, block, w // block, block, *cropped.shape[2:]).mean(axis=(1, 3))


def relative_mse(estimate, reference, epsilon):
    """ErrorMeasure's relMSE: the mean over pixels and channels of (x - r)^2 / (r^2 + epsilon),
    non-finite terms left out."""
    import numpy as np
    terms = ((estimate - reference) ** 2 / (reference ** 2 + epsilon)).ravel()
    terms = terms[np.isfinite(terms)]
    return float(terms.mean())


def cross_relative_mse(estimate, half_a, half_b, epsilon, denominator=None):
    """relMSE against the truth from two independent half references A and B: the mean over
    pixels and channels of (x - A)(x - B) / (D^2 + epsilon), non-finite terms left out. For an
    estimate x independent of both, E[(x - A)(x - B)] = (x - truth)^2 exactly: the numerator
    holds no term of the references' noise, at any noise level.

    D is the reference R = (A + B) / 2 unless given (ErrorMeasure's convention). Per pixel
    (x - A)(x - B) = (x - R)^2 - (A - B)^2 / 4, so with D = R this is relMSE(x, R) minus
    reference_noise_floor, term by term: the floor subtraction the reports make is this
    estimator. What it leaves is the denominator's bias: R comes from the same halves as the
    numerator (a pixel whose halves came out dark gets a small D and a large weight), an error
    that grows with the floor and is no longer small once the floor nears the relMSE. With a D
    independent of A and B the estimate is unbiased for the MSE weighted by 1 / (D^2 + epsilon)."""
    import numpy as np
    weight_image = 0.5 * (half_a + half_b) if denominator is None else denominator
    terms = ((estimate - half_a) * (estimate - half_b) / (weight_image ** 2 + epsilon)).ravel()
    terms = terms[np.isfinite(terms)]
    return float(terms.mean())
