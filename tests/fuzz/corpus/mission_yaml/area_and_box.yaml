# A mission over a flight area, every kind of value: numbers, lists, strings, booleans, comments.
home: {latitude_deg: 50.7260, longitude_deg: 7.0863, altitude_amsl_m: 60.0}
mission:
  time_limit_s: 600
  box_min_m: [-20, -20, 0]
  box_max_m: [20, 20, 15.5]
area:
  polygon_latlon: "50.7258,7.0860; 50.7258,7.0866; 50.7262,7.0866"
  min_height_m: 0
  max_height_m: 25
cost:
  turn_weight_per_rad: 30000
map: ~
