# placeholder until the solver tests land
