# fuzz targets are added per reader
