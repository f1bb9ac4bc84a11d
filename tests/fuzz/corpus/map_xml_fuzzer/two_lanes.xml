<?xml version="1.0"?>
<ArgoverseVectorMap city="FUZZ">
  <node id="1" x="0" y="0" />
  <node id="2" x="10" y="0" />
  <way lane_id="7">
    <tag k="has_traffic_control" v="False" />
    <tag k="turn_direction" v="NONE" />
    <tag k="is_intersection" v="False" />
    <tag k="l_neighbor_id" v="None" />
    <tag k="r_neighbor_id" v="None" />
    <tag k="successor" v="8" />
    <nd ref="1" />
    <nd ref="2" />
  </way>
  <way lane_id="8">
    <tag k="has_traffic_control" v="False" />
    <tag k="turn_direction" v="NONE" />
    <tag k="is_intersection" v="False" />
    <tag k="l_neighbor_id" v="None" />
    <tag k="r_neighbor_id" v="None" />
    <nd ref="1" />
    <nd ref="2" />
  </way>
</ArgoverseVectorMap>
