# One named value of a Diagnostics message.

string key  # name of the value
string value  # value as text
