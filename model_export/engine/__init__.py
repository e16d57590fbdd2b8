"""The garment engine: our parametric garment programs, fitted to any body, writing GarmentCodeData-layout samples."""
