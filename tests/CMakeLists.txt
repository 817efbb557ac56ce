# Integration tests that cross layers (unit tests live beside the code they test).
