"""Small cases for the sweep tests (few links: each test stays fast)."""

TOW = """title = "sweep test tow"
[simulation]
duration = "4 s"
output_interval = "0.1 s"
[ship]
speed = "5 kn"
[cable_types.armored]
diameter = "0.68 in"
mass_per_length = "1.2 lb/ft"
normal_drag = 1.5
tangential_drag = 0.01
[[cables]]
name = "main"
sections = [{ type = "armored", length = "200 m", links = 10 }]
to = "fish"
[bodies.fish]
kind = "point"
mass = "400 kg"
volume = "0.1 m^3"
drag_area = "0.4 m^2"
"""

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
