"""The GarmentCode pattern format: schema, geometry, validation, the extended edge representation, rendering."""
