"""The study (issue 5): hypotheses across ages, designs, infant data and statistics."""
