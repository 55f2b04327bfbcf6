# rover-mdp command: see main.cpp
