"""Sound: clips synthesised in code, a small numpy mixer, and cues keyed by the match
session's event log (so a rollback never plays a blow twice).

- `synth`: every clip as a float32 mono array at 48 kHz, made from numbers (a struck
  head's material gives its hit sound's pitch and ring time).
- `mixer`: voices with gain and pan, a fade-out for a cancelled cue, a limiter.
- `cues`: which clip an event plays, where it sits in the stereo field, and when it
  starts (a late-confirmed event starts at its offset, not from its beginning).
- `output`: the sound device through miniaudio, or silence with one warning line.
"""
