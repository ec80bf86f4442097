"""The API's routes, one module per resource; each handler only translates HTTP."""
