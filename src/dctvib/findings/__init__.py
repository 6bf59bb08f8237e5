"""The paper's findings and their verdicts over the parameter ensembles."""
