Header header
string my_mac_addr
string their_mac_addr
float32[] rssi
