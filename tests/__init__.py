"""gearcrack test suite."""
