"""Running obligations: the catalogue, selection, worker lanes, budgets and accepted findings."""
