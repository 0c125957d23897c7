"""Job: the speed and accuracy suite (forward and inverse methods, failure map, throughput, trade tables), scored
against the mpmath oracle."""
