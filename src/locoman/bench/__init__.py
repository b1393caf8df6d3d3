"""The timing harnesses of ``locoman bench`` (above the library: nothing below imports them)."""
