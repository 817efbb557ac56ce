# Real-device drivers behind the HAL interfaces: Kobuki base (serial), Xtion via OpenNI2.
