<?xml version="1.0"?>
<ArgoverseVectorMap city="FUZZ">
  <node id="1" x="0" y="0" />
  <node id="2" x="10" y="0" />
  <x[2J />
</ArgoverseVectorMap>
