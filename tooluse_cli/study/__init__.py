"""The study: hypotheses across ages, designs, infant data and statistics."""
