"""Small cases for the sweep tests (few links: each test stays fast)."""

from _support.sea_cases import towed_case

TOW_KEYS = {  # a 200 m tow of 10 links at 5 kn
    "title": "sweep test tow", "duration": "4 s", "output_interval": "0.1 s", "speed": "5 kn",
    "cable": {"diameter": "0.68 in", "mass_per_length": "1.2 lb/ft", "normal_drag": 1.5, "tangential_drag": 0.01},
    "length": "200 m", "links": 10, "body": {"mass": "400 kg", "volume": "0.1 m^3", "drag_area": "0.4 m^2"},
}  # fmt: skip
TOW = towed_case(**TOW_KEYS)

# the same tow heaved at the tow point (dynamic points), and with a pay-out table (cross-key checks)
HEAVED = (
    TOW
    + """
[[ship.tow_point_motion]]
axis = "z"
amplitude = "1 m"
period = "6 s"
"""
)
PAYOUT = (
    TOW
    + """
[payout]
cable = "main"
rate = "0 m/s"
min_length = "1 m"
max_length = "25 m"
"""
)

# the sweep tow in a long-crested JONSWAP sea of few components: a cheap run
SEA = towed_case(**{**TOW_KEYS, "duration": "60 s", "output_interval": "0.2 s"}, waves={
    "spectrum": "jonswap", "significant_height": "2 m", "peak_period": "6 s", "components": 40, "seed": 0})  # fmt: skip
