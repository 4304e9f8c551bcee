#!/usr/bin/python3
"""The statistics of scripts/robustness.py (scripts/robust_stats.py) on samples
whose answers are known: the exact Wilcoxon signed-rank p values from the
enumeration of sign patterns a table gives, and the bootstrap interval's
bounds.

Usage: robust_stats_test.py SOURCE_DIR
"""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(sys.argv.pop(1) if len(sys.argv) > 1 else ".", "scripts"))
import robust_stats  # noqa: E402


class WilcoxonExact(unittest.TestCase):
    def test_five_pairs_all_one_way_give_the_smallest_p_two_in_32(self):
        w, n, p = robust_stats.wilcoxon_exact([3.0, 5.0, 4.0, 9.0, 2.5], [1.0, 1.0, 1.0, 1.0, 1.0])
        self.assertEqual((w, n), (15.0, 5))
        self.assertEqual(p, 2 / 32)
        self.assertEqual(robust_stats.wilcoxon_exact([1.0] * 5, [3.0, 5.0, 4.0, 9.0, 2.5])[2],
                         2 / 32)

    def test_one_of_five_against_the_others_counts_the_sign_patterns(self):
        # Ranks 1..5, the difference of rank 2 negative: W+ = 13. Of the 32
        # patterns, W+ >= 13 for 3 (sums 13, 14, 15) and W+ <= 2 for 3.
        w, n, p = robust_stats.wilcoxon_exact([1.0, -2.0, 3.0, 4.0, 5.0], [0.0] * 5)
        self.assertEqual((w, n), (13.0, 5))
        self.assertEqual(p, 6 / 32)

    def test_a_sample_at_the_centre_has_p_one(self):
        # W+ = 1 + 4 = 5, the centre (1 + 2 + 3 + 4) / 2 = 5: every pattern
        # is at least as far from it.
        w, n, p = robust_stats.wilcoxon_exact([1.0, -2.0, -3.0, 4.0], [0.0] * 4)
        self.assertEqual((w, n), (5.0, 4))
        self.assertEqual(p, 1.0)

    def test_six_pairs_one_small_loss_against_the_table(self):
        # Ranks 1..6, the difference of rank 1 negative: W+ = 20 of 21. W+ >= 20
        # for 2 of the 64 patterns (20, 21) and W+ <= 1 for 2: p = 4/64, the
        # 0.0625 of the tables of the exact distribution at n = 6, W = 1.
        w, n, p = robust_stats.wilcoxon_exact([-0.5, 1.0, 1.5, 2.0, 2.5, 3.0], [0.0] * 6)
        self.assertEqual((w, n), (20.0, 6))
        self.assertEqual(p, 4 / 64)

    def test_zero_differences_are_dropped_and_ties_share_their_rank(self):
        # Differences 0, 2, 2, -1: the zero goes; |d| ranks 2.5, 2.5, 1; W+ = 5.
        # W+ over the 8 patterns: 0, 1, 2.5, 2.5, 3.5, 3.5, 5, 6; the centre 3,
        # |W+ - 3| >= 2 for 0, 1, 5 and 6.
        w, n, p = robust_stats.wilcoxon_exact([1.0, 4.0, 5.0, 0.0], [1.0, 2.0, 3.0, 1.0])
        self.assertEqual((w, n), (5.0, 3))
        self.assertEqual(p, 4 / 8)

    def test_no_difference_at_all_is_p_one(self):
        self.assertEqual(robust_stats.wilcoxon_exact([2.0, 3.0], [2.0, 3.0]), (0, 0, 1.0))


class BootstrapInterval(unittest.TestCase):
    def test_a_constant_sample_has_both_bounds_at_its_value(self):
        self.assertEqual(robust_stats.bootstrap_interval([2.5] * 5), (2.5, 2.5))

    def test_the_bounds_lie_between_the_sample_extremes_around_its_mean(self):
        low, high = robust_stats.bootstrap_interval([1.0, 2.0, 3.0, 4.0, 5.0])
        self.assertLess(1.0, low)
        self.assertLess(low, 3.0)
        self.assertLess(3.0, high)
        self.assertLess(high, 5.0)

    def test_the_same_seed_gives_the_same_interval(self):
        sample = [0.3, 1.7, 0.9, 2.2, 1.1]
        self.assertEqual(robust_stats.bootstrap_interval(sample),
                         robust_stats.bootstrap_interval(sample))


if __name__ == "__main__":
    unittest.main()
