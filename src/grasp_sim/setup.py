from glob import glob

from setuptools import find_packages, setup

package_name = 'grasp_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/objects', glob('objects/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Grasp cell developers',
    maintainer_email='cell@example.org',
    description='pybullet grasping cell behind real-driver interfaces, and the grasp executor.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'sim_node = grasp_sim.sim_node:main',
            'grasp_executor = grasp_sim.grasp_executor:main',
        ],
    },
)
