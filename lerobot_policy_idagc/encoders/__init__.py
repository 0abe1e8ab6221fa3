"""Per-modality encoders, each mapping one input to tokens of the trunk width."""
