"""`idagc-report`: the paper's comparisons, reproduced in the simulator, written to report/index.md."""
