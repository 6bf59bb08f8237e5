"""What every analysis's result shares: ``returns_figure``, the repr, confidence intervals, rank
correlations."""
