# placeholder until the render tests land
