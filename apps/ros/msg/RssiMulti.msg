Header header
Rssi[] data
