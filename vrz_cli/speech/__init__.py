"""Speech: text-to-speech engines, alignment, visemes, coarticulation, face geometry."""
