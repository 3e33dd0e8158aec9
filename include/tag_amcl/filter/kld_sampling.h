#pragma once
// KLD-sampling bound (Fox, "Adapting the sample size in particle filters
// through KLD-sampling", IJRR 2003, eq. 13 with the Wilson–Hilferty
// approximation): the number of samples that keeps the Kullback–Leibler
// divergence between the sample-based and the true posterior below `err`
// with probability `z`-quantile, given `k` occupied bins.

namespace tag_amcl {

// amcl: kld_err (epsilon) and kld_z (the upper standard-normal quantile,
// 0.99 in amcl's parameter — amcl uses it directly as z_{1-delta}).
// Returns the bound clamped to [min_samples, max_samples]; k <= 1 gives
// max_samples, as amcl (one bin says nothing about the spread).
int KldSampleBound(int k, double err, double z, int min_samples, int max_samples);

}  // namespace tag_amcl
